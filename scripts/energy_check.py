#!/usr/bin/python3
"""Energy conservation of every dust method with an adiabatic gas, against the time step.

Runs build/apps/mote-box (3D periodic box, 8^3 gas particles, dust-to-gas 1, random velocities of
0.5, constant t_s = 0.02, to t = 0.2; the scene of DustTest.AdiabaticBoxConservesEnergy) for each
dust method at several Courant factors, and writes OUT/energy.csv and OUT/energy.png: the change
of the total energy etot over the run, relative to the kinetic energy the run dissipates, against
the Courant factor. Two-fluid explicit drag runs with dust.c_drag = 3 c_cour, since t_s sets its
step. A method whose heating lost part of the dissipated energy would show a floor that does not
fall with the step.

Run with /usr/bin/python3:  energy_check.py [--build build] [--out out/energy] [--nx 8]
"""
import argparse
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_ev import read_ev  # noqa: E402

METHODS = [
    ("heavy", ["dust.method=heavy"]),
    ("tva", ["dust.method=tva"]),
    ("one_fluid", ["dust.method=one_fluid"]),
    ("two_fluid", ["dust.method=two_fluid"]),
    ("two_fluid implicit", ["dust.method=two_fluid", "dust.drag_integration=implicit"]),
]
COURANT = [0.3, 0.15, 0.075, 0.0375]


def run(app, out, nx, keys, c):
    cmd = [app, f"setup.nx={nx}", "setup.vrandom=0.5", "setup.dust_to_gas=1", "dust.ts=0.02",
           "run.tmax=0.2", "run.dtout=0.2", f"timestep.c_cour={c}", f"timestep.c_force={c}",
           f"dust.c_drag={min(1.0, 3 * c)}", "--threads", "1", "--out", out] + keys
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    labels, rows = read_ev(os.path.join(out, "snap.ev"))
    col = {name: i for i, name in enumerate(labels)}
    first, last = rows[0], rows[-1]
    de = last[col["etot"]] - first[col["etot"]]
    dekin = last[col["ekin"]] - first[col["ekin"]]
    return de, dekin, first[col["etot"]], len(rows) - 1


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--out", default="out/energy")
    ap.add_argument("--nx", type=int, default=8)
    a = ap.parse_args()
    app = os.path.join(a.build, "apps", "mote-box")
    if not os.access(app, os.X_OK):
        sys.exit(f"energy_check.py: {app} not found: build first (bash scripts/run_tests.sh)")
    os.makedirs(a.out, exist_ok=True)
    lines = ["method,c_cour,rows,dE_over_E0,dEkin_over_E0,abs_dE_over_dEkin"]
    plt.figure(figsize=(6, 4.5))
    for name, keys in METHODS:
        ys = []
        for c in COURANT:
            de, dekin, e0, rows = run(app, os.path.join(a.out, "run"), a.nx, keys, c)
            ys.append(abs(de / dekin))
            lines.append(f"{name},{c},{rows},{de / e0:.6e},{dekin / e0:.6e},{ys[-1]:.6e}")
            print(f"{name:20s} c_cour {c:6.4f}: |dE/dE_kin| {ys[-1]:.3e} (dE/E0 {de / e0:+.3e})", flush=True)
        plt.loglog(COURANT, ys, "o-", label=name)
    ref = [3e-3 * (c / COURANT[0]) ** 2 for c in COURANT]
    plt.loglog(COURANT, ref, "k:", label="∝ dt²")
    plt.xlabel("Courant factor (dt)")
    plt.ylabel("|ΔE| / |ΔE_kin| to t = 0.2")
    plt.title(f"adiabatic dusty box, {a.nx}³, ε = 0.5, t_s = 0.02")
    plt.legend(fontsize=8)
    plt.grid(True, which="both", alpha=0.3)
    plt.tight_layout()
    with open(os.path.join(a.out, "energy.csv"), "w") as fh:
        fh.write("\n".join(lines) + "\n")
    plt.savefig(os.path.join(a.out, "energy.png"), dpi=120)
    print(f"wrote {a.out}/energy.csv and {a.out}/energy.png")


if __name__ == "__main__":
    main()
