#!/usr/bin/python3
"""Plot the growth of the seeded dust-density mode of mote-dustybox runs against linear theory.

Each DIR is the --out of a `mote-dustybox setup.mode=M ...` run: its snapshots give the
particles' mode, |rho_d(k)| over its value at t = 0, with rho_d(k) = (1/V) sum_a m_a exp(-i k x_a)
over the dust's mass (two_fluid: the dust particles; one_fluid: m_a eps_a), and its
dustybox_mode.csv the linear theory the app wrote (the same for runs of one scene).
Run with /usr/bin/python3:  plot_dustybox_mode.py PNG DIR [DIR ...] [--title T]
"""
import argparse
import glob
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def scene_value(scene, key):
    """The value of `key = value` in the [setup] section of the scene text stored in a snapshot."""
    section = None
    for line in scene.splitlines():
        line = line.split("#", 1)[0].strip()
        if line.startswith("[") and line.endswith("]"):
            section = line[1:-1]
        elif section == "setup" and "=" in line:
            k, v = (w.strip() for w in line.split("=", 1))
            if k == key:
                return v
    return None


def read_csv(path):
    """The columns of a CSV the app wrote ('#' comment lines, a header, rows) by name."""
    with open(path) as fh:
        lines = [ln.strip() for ln in fh if ln.strip() and not ln.startswith("#")]
    names = lines[0].split(",")
    rows = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return {n: rows[:, i] for i, n in enumerate(names)}


def run_modes(directory):
    """(label, times, growth) of the dust mode in the snapshots of one run."""
    files = sorted(glob.glob(os.path.join(directory, "snap_*.h5")))
    if not files:
        sys.exit(f"plot_dustybox_mode: no snapshots snap_*.h5 in {directory}")
    times, amps, label = [], [], directory
    for path in files:
        with h5py.File(path, "r") as f:
            hd, p = f["header"], f["particles"]
            scene = hd["mote_scene"][()].decode()
            mode = int(scene_value(scene, "mode") or 0)
            if mode <= 0:
                sys.exit(f"plot_dustybox_mode: {path}: the run seeds no mode (setup.mode = 0)")
            n = len(p["rho"])
            x = np.asarray(p["xyz"]).reshape(n, -1)[:, 0]
            itype = np.asarray(p["itype"])
            mass = np.asarray(hd["massoftype"])[itype - 1]
            method = hd["dust_method"][()].decode()
            if method == "one_fluid":
                mass = mass * np.asarray(p["dustfrac"])
            elif method == "two_fluid":
                mass = np.where(itype == 7, mass, 0.0)
            else:
                sys.exit(f"plot_dustybox_mode: {path}: dust method {method} is not two_fluid or one_fluid")
            times.append(float(hd["time"][()]))
            amps.append(abs(np.sum(mass * np.exp(-2j * np.pi * mode * x))))
            label = f"{method}, {int(scene_value(scene, 'nx'))} per unit length"
    return label, np.array(times), np.array(amps) / amps[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("png")
    ap.add_argument("dirs", nargs="+")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    linear = None
    for d in a.dirs:
        label, t, g = run_modes(d)
        ax.semilogy(t, g, "o-", ms=3, lw=1, label=label)
        csv = os.path.join(d, "dustybox_mode.csv")
        if os.path.exists(csv):
            data = read_csv(csv)
            if linear is None or data["t"][-1] > linear["t"][-1]:
                linear = data
    if linear is not None:
        ax.semilogy(linear["t"], linear["growth"], "k-", lw=2, label="linear theory", zorder=0)
    ax.set_xlabel("t")
    ax.set_ylabel(r"$|\hat\rho_d(k, t)| \,/\, |\hat\rho_d(k, 0)|$")
    ax.set_title(a.title or "dusty box: growth of a seeded dust-density mode")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    print(f"plot_dustybox_mode: wrote {a.png}")


if __name__ == "__main__":
    main()
