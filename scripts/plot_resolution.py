#!/usr/bin/python3
"""Kinetic energy of the dusty wave against time at each resolution, one panel per method, over
the exact curve (Laibe & Price 2012a, Fig. 9). Input: resolution_ke.csv from mote-dustywave-study.
Usage: plot_resolution.py CSV PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    rows = {}
    with open(sys.argv[1]) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            rows.setdefault(r["method"], {}).setdefault(int(r["N"]), []).append(
                (float(r["t"]), float(r["ekin"]), float(r["ekin_exact"])))
    names = {"two_fluid": "two-fluid", "one_fluid": "one-fluid (full)", "tva": "one-fluid (terminal velocity)"}
    fig, axes = plt.subplots(1, len(rows), figsize=(5.2 * len(rows), 4.5), sharey=True, squeeze=False)
    for ax, (method, by_n) in zip(axes[0], rows.items()):
        cmap = plt.get_cmap("viridis")
        for k, (n, pts) in enumerate(sorted(by_n.items())):
            t, e, _ = zip(*pts)
            ax.plot(t, e, color=cmap(k / max(1, len(by_n) - 1)), label=f"{n} per wavelength")
        t, _, ex = zip(*sorted(by_n.items())[-1][1])
        ax.plot(t, ex, "k--", lw=1.5, label="exact")
        ax.set_title(f"{names.get(method, method)}, K = 100")
        ax.set_xlabel("t")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    axes[0][0].set_ylabel("kinetic energy per wavelength")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
