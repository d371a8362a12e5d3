#!/usr/bin/python3
"""Surface density and dust fraction of a mote-dustydisc snapshot, face-on and edge-on, and the
radial drift against Nakagawa-Sekiya-Hayashi when the drift CSV is given.
Usage: plot_disc.py SNAPSHOT.h5 PNG [DRIFT_CSV]"""
import csv
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.colors import LogNorm


def load(path):
    with h5py.File(path, "r") as f:
        p, h = f["particles"], f["header"]
        x = p["xyz"][:]
        itype = p["itype"][:]
        mtype = h["massoftype"][:]
        m = mtype[itype - 1]
        eps = None
        for name in ("eps", "dustfrac"):
            if name in p:
                eps = p[name][:].reshape(len(x))
        t = float(h["time"][()])
        method = h["dust_method"][()].decode() if "dust_method" in h else "?"
        gsize = float(h["grainsize"][()]) * 1.495978707e13 if "grainsize" in h else float("nan")
    if eps is not None:  # one fluid: each particle carries both phases
        mg, md = m * (1 - eps), m * eps
        return x, x, mg, md, t, method, gsize
    gas, dust = itype == 1, itype == 7
    return x[gas], x[dust], m[gas], m[dust], t, method, gsize


def main():
    if len(sys.argv) not in (3, 4):
        sys.exit(__doc__)
    xg, xd, mg, md, t, method, gsize = load(sys.argv[1])
    rmax = np.percentile(np.hypot(xg[:, 0], xg[:, 1]), 99)
    nb = int(np.clip(np.sqrt(len(xg)) / 2.5, 40, 200))
    edges = np.linspace(-rmax, rmax, nb + 1)
    area = (edges[1] - edges[0]) ** 2
    sg, _, _ = np.histogram2d(xg[:, 0], xg[:, 1], bins=[edges, edges], weights=mg)
    sd, _, _ = np.histogram2d(xd[:, 0], xd[:, 1], bins=[edges, edges], weights=md)
    sg /= area
    sd /= area
    # edge-on: R-z plane (azimuthally collapsed, per unit R and z)
    rg, rd = np.hypot(xg[:, 0], xg[:, 1]), np.hypot(xd[:, 0], xd[:, 1])
    zmax = np.percentile(np.abs(xg[:, 2]), 99.5)
    redges = np.linspace(0, rmax, nb + 1)
    zedges = np.linspace(-zmax, zmax, nb // 2 + 1)
    eg, _, _ = np.histogram2d(rg, xg[:, 2], bins=[redges, zedges], weights=mg)
    ed, _, _ = np.histogram2d(rd, xd[:, 2], bins=[redges, zedges], weights=md)
    ncols = 3 if len(sys.argv) == 4 else 2
    fig, ax = plt.subplots(2, ncols, figsize=(5.2 * ncols, 9))
    # gas (log scale) and dust-to-gas ratio, face-on (row 0) and edge-on (row 1)
    views = [(sg, sd, [-rmax, rmax, -rmax, rmax], "equal", "face-on", "gas surface density (M$_\\odot$/au$^2$)",
              ("x (au)", "y (au)")),
             (eg, ed, [0, rmax, -zmax, zmax], "auto", "edge-on", "gas mass in R-z", ("R (au)", "z (au)"))]
    for row, (gas, dust, ext, aspect, view, gas_title, labels) in enumerate(views):
        pos = gas[gas > 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            frac = np.where(gas > 0, dust / gas, np.nan)
        panels = [(gas, dict(norm=LogNorm(vmin=pos.min(), vmax=pos.max()), cmap="magma"), f"{gas_title}, {view}"),
                  (frac, dict(cmap="viridis", vmin=np.nanpercentile(frac, 2), vmax=np.nanpercentile(frac, 98)),
                   f"dust-to-gas ratio, {view}")]
        for col, (data, style, title) in enumerate(panels):
            im = ax[row, col].imshow(data.T, origin="lower", extent=ext, aspect=aspect, **style)
            ax[row, col].set_title(title)
            ax[row, col].set_xlabel(labels[0])
            ax[row, col].set_ylabel(labels[1])
            fig.colorbar(im, ax=ax[row, col], shrink=0.8)
    if ncols == 3:
        rows = []
        with open(sys.argv[3]) as f:
            rows = list(csv.DictReader(l for l in f if not l.startswith("#")))
        R = [float(r["R"]) for r in rows]
        ax[0, 2].plot(R, [float(r["vr_dust"]) for r in rows], "o-", label="dust $v_R$ (midplane)")
        ax[0, 2].plot(R, [float(r["vr_dust_nsh"]) for r in rows], "k--", label="NSH")
        ax[0, 2].plot(R, [float(r["vr_rel"]) for r in rows], "s-", label="dust $-$ gas $v_R$")
        ax[0, 2].plot(R, [float(r["vr_rel_nsh"]) for r in rows], "k:", label="NSH, dust $-$ gas")
        ax[0, 2].set_xlabel("R (au)")
        ax[0, 2].set_ylabel("radial velocity (au / (yr/2$\\pi$))")
        ax[0, 2].set_title("radial drift")
        ax[0, 2].legend(fontsize=8)
        ax[0, 2].grid(alpha=0.3)
        ax[1, 2].plot(R, [float(r["St"]) for r in rows], "o-")
        ax[1, 2].set_xlabel("R (au)")
        ax[1, 2].set_ylabel("midplane Stokes number")
        ax[1, 2].set_yscale("log")
        ax[1, 2].grid(alpha=0.3)
    fig.suptitle(f"mote-dustydisc: {method}, grains {gsize:.3g} cm, t = {t / (2 * np.pi):.3g} yr")
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=110)


if __name__ == "__main__":
    main()
