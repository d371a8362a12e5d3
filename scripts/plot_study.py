#!/usr/bin/python3
"""Error against wall time for every configuration of a mote-study run, with the Pareto front,
the tolerance, the cheapest configuration meeting it and dust.method = auto's choices marked.
Colour: dust method; marker: kernel; filled: double, open: float.
Usage: plot_study.py RESULTS_CSV PNG TOLERANCE"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

COLOURS = {"two_fluid": "tab:blue", "two_fluid_implicit": "tab:cyan", "one_fluid": "tab:red",
           "tva": "tab:green", "tva_eps": "tab:olive", "heavy": "tab:purple"}
MARKERS = {"M4": "o", "M5": "v", "M6": "s", "WendlandC2": "^", "WendlandC4": "D", "WendlandC6": "P"}


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    title = ""
    with open(sys.argv[1]) as f:
        lines = f.readlines()
    comments = [l[1:].strip() for l in lines if l.startswith("#")]
    if comments:
        title = comments[0].replace("mote-study ", "")
    rows = [r for r in csv.DictReader(l for l in lines if not l.startswith("#")) if r["status"] == "ok"]
    tol = float(sys.argv[3])
    fig, ax = plt.subplots(figsize=(8.5, 6))
    for r in rows:
        c = COLOURS.get(r["method"], "k")
        m = MARKERS.get(r["kernel"], "x")
        filled = r["precision"] == "double"
        ax.scatter(float(r["wall_s"]), float(r["error"]), marker=m, s=36,
                   facecolors=c if filled else "none", edgecolors=c, linewidths=1.2, zorder=3)
    front = sorted((float(r["wall_s"]), float(r["error"])) for r in rows if r["pareto"] == "1")
    if front:
        xs, ys = [], []
        for x, y in front:
            if xs:
                xs.append(x)
                ys.append(ys[-1])
            xs.append(x)
            ys.append(y)
        ax.plot(xs, ys, "k-", lw=1.0, alpha=0.7, zorder=2, label="Pareto front")
    autos = [r for r in rows if r["auto"] == "1"]
    if autos:
        ax.scatter([float(r["wall_s"]) for r in autos], [float(r["error"]) for r in autos], s=180,
                   facecolors="none", edgecolors="orange", linewidths=2.0, zorder=4, label="dust.method = auto")
    meets = [r for r in rows if r["meets_tol"] == "1"]
    if meets:
        best = min(meets, key=lambda r: float(r["wall_s"]))
        ax.scatter([float(best["wall_s"])], [float(best["error"])], marker="*", s=320, c="gold",
                   edgecolors="k", zorder=5,
                   label=f"cheapest meeting the tolerance: {best['method']}, {best['kernel']}, "
                         f"{best['precision']}, nx = {best['nx']}")
    ax.axhline(tol, color="gray", ls="--", lw=1, label=f"tolerance {tol:g}")
    for meth, c in COLOURS.items():
        if any(r["method"] == meth for r in rows):
            ax.scatter([], [], color=c, marker="o", label=meth.replace("_", " "))
    for kern, m in MARKERS.items():
        if any(r["kernel"] == kern for r in rows):
            ax.scatter([], [], facecolors="none", edgecolors="k", marker=m, label=kern)
    if any(r["precision"] == "float" for r in rows):
        ax.scatter([], [], facecolors="none", edgecolors="gray", marker="o", label="open: float")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("wall time of the steps (s)")
    ax.set_ylabel("error")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7, loc="best", ncol=2)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=120)


if __name__ == "__main__":
    main()
