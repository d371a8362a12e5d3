#!/usr/bin/python3
"""Plot columns of a Phantom-style .ev time-series log against time.

.ev format: a '#' header line of numbered, labelled columns, e.g.
    # [01   time] [02   ekin] [03  etherm] [04  etot]
then whitespace-separated numbers, one output time per row. Later '#' lines (e.g. a repeated
header after a restart) are skipped; the first header names the columns.
Run with /usr/bin/python3:  plot_ev.py EVFILE PNG [columns...] [--x time] [--logy] [--overlay]
Columns are given by label (ekin) or number (2); the default is every column except the x one.
"""
import argparse
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

LABEL = re.compile(r"\[\s*(\d+)\s+([^\]]*?)\s*\]")


def read_ev(path):
    labels, rows = None, []
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            s = line.strip()
            if not s:
                continue
            if s.startswith("#"):
                if labels is None:
                    found = LABEL.findall(s)
                    if found:
                        labels = [name for _, name in sorted(found, key=lambda p: int(p[0]))]
                continue
            try:
                rows.append([float(v) for v in s.split()])
            except ValueError as err:
                sys.exit(f"{path}:{lineno}: {err}")
    if not rows:
        sys.exit(f"{path}: no data rows")
    width = len(rows[0])
    rows = [r for r in rows if len(r) == width]
    if labels is None or len(labels) != width:
        labels = [f"col{i + 1}" for i in range(width)] if labels is None else \
            (labels + [f"col{i + 1}" for i in range(len(labels), width)])[:width]
    return labels, np.array(rows)


def pick(labels, key):
    if key in labels:
        return labels.index(key)
    if key.isdigit() and 1 <= int(key) <= len(labels):
        return int(key) - 1
    sys.exit(f"unknown column '{key}' (columns: {', '.join(labels)})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("ev")
    ap.add_argument("png")
    ap.add_argument("columns", nargs="*", help="labels or 1-based numbers to plot")
    ap.add_argument("--x", default=None, help="abscissa column (default: 'time' or column 1)")
    ap.add_argument("--logy", action="store_true", help="logarithmic y axes")
    ap.add_argument("--overlay", action="store_true", help="all columns in one panel")
    ap.add_argument("--title", default=None)
    args = ap.parse_args()

    labels, data = read_ev(args.ev)
    ix = pick(labels, args.x) if args.x else (labels.index("time") if "time" in labels else 0)
    cols = [pick(labels, c) for c in args.columns] or [i for i in range(len(labels)) if i != ix]
    if not cols:
        sys.exit(f"{args.ev}: only one column")
    t = data[:, ix]

    n = 1 if args.overlay else len(cols)
    fig, axes = plt.subplots(n, 1, figsize=(7.0, 1.2 + 2.3 * n), sharex=True, squeeze=False,
                             constrained_layout=True)
    for k, c in enumerate(cols):
        ax = axes[0 if args.overlay else k][0]
        y = data[:, c]
        ax.plot(t, y, "-", lw=1.3, label=labels[c])
        if args.logy and np.all(y > 0):
            ax.set_yscale("log")
        if not args.overlay:
            ax.set_ylabel(labels[c])
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8, frameon=False)
    axes[-1][0].set_xlabel(labels[ix])
    fig.suptitle(args.title if args.title is not None else args.ev.rsplit("/", 1)[-1], fontsize=10)
    fig.savefig(args.png, dpi=130)
    print(f"wrote {args.png} ({', '.join(labels[c] for c in cols)} vs {labels[ix]})")


if __name__ == "__main__":
    main()
