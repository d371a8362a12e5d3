#!/usr/bin/python3
"""Maps of a 2D MHD snapshot: density, magnetic pressure |B|^2/2 and h|div B|/|B|.

usage: /usr/bin/python3 scripts/plot_mhd.py SNAPSHOT.h5 OUT.png [TITLE]
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    with h5py.File(sys.argv[1], "r") as f:
        p = f["particles"]
        xyz = p["xyz"][:]
        rho = p["rho"][:]
        B = p["Bxyz"][:]
        h = p["h"][:]
        divb = p["divB"][:]
        hd = f["header"]
        t = float(hd["time"][()]) if "time" in hd else float(hd.attrs.get("time", float("nan")))
    x, y = xyz[:, 0], xyz[:, 1]
    b = np.sqrt((B ** 2).sum(axis=1))
    ratio = np.where(b > 0, h * np.abs(divb) / np.maximum(b, 1e-300), 0.0)
    panels = [("density", rho, "viridis"), ("magnetic pressure |B|^2/2", 0.5 * b ** 2, "magma"),
              ("h|div B|/|B|", np.log10(np.maximum(ratio, 1e-6)), "cividis")]
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6))
    for ax, (name, val, cmap) in zip(axes, panels):
        sc = ax.scatter(x, y, c=val, s=1.5, cmap=cmap, linewidths=0)
        ax.set_aspect("equal")
        ax.set_title(name if "div" not in name else "log10 " + name)
        fig.colorbar(sc, ax=ax, shrink=0.85)
    title = sys.argv[3] if len(sys.argv) > 3 else sys.argv[1]
    fig.suptitle(f"{title}, t = {t:.3g}")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=72)
    print("wrote", sys.argv[2])


if __name__ == "__main__":
    main()
