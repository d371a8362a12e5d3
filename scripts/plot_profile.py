#!/usr/bin/python3
"""Plot a 1D profile CSV written by a Mote app against its exact solution.

CSV format: optional '#' comment lines (anywhere; the app writes error norms there), one header
line of comma-separated column names, then comma-separated numbers. For every column Q that has
a matching Q_exact column, one panel shows Q as points and Q_exact as a line against the x column.
Run with /usr/bin/python3:  plot_profile.py CSV PNG [--title T] [--xcol x] [--all] [--xlim A B]
"""
import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    """Return (column names, dict name -> float array, comment lines)."""
    comments, header, rows = [], None, []
    with open(path) as fh:
        for lineno, line in enumerate(fh, 1):
            line = line.strip()
            if not line:
                continue
            if line.startswith("#"):
                text = line.lstrip("#").strip()
                if text:
                    comments.append(text)
                continue
            fields = [f.strip() for f in line.split(",")]
            if header is None:
                header = fields
                continue
            if len(fields) != len(header):
                sys.exit(f"{path}:{lineno}: {len(fields)} fields, header has {len(header)}")
            try:
                rows.append([float(f) for f in fields])
            except ValueError as err:
                sys.exit(f"{path}:{lineno}: {err}")
    if header is None:
        sys.exit(f"{path}: no header line")
    data = np.array(rows, dtype=float).reshape(-1, len(header))
    return header, {name: data[:, i] for i, name in enumerate(header)}, comments


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("png")
    ap.add_argument("--title", default=None, help="figure title (default: the CSV file name)")
    ap.add_argument("--xcol", default="x", help="column used as abscissa (default: x)")
    ap.add_argument("--all", action="store_true",
                    help="also plot columns that have no _exact partner (points only)")
    ap.add_argument("--xlim", nargs=2, type=float, default=None, metavar=("XMIN", "XMAX"))
    args = ap.parse_args()

    header, cols, comments = read_csv(args.csv)
    if args.xcol not in cols:
        sys.exit(f"{args.csv}: no column '{args.xcol}' (columns: {', '.join(header)})")
    x = cols[args.xcol]

    quantities = [q for q in header
                  if q != args.xcol and not q.endswith("_exact") and q + "_exact" in cols]
    if args.all or not quantities:
        quantities = [q for q in header if q != args.xcol and not q.endswith("_exact")]
    if not quantities:
        sys.exit(f"{args.csv}: nothing to plot besides '{args.xcol}'")

    n = len(quantities)
    ncols = 1 if n == 1 else 2
    nrows = (n + ncols - 1) // ncols
    fig, axes = plt.subplots(nrows, ncols, figsize=(6.0 * ncols, 3.2 * nrows + 0.9),
                             squeeze=False, sharex=True, constrained_layout=True)
    order = np.argsort(x, kind="stable")
    marker = 3.0 if len(x) < 2000 else 1.0
    for k, q in enumerate(quantities):
        ax = axes[k // ncols][k % ncols]
        ax.plot(x, cols[q], ".", ms=marker, color="tab:blue", label=q, rasterized=len(x) > 5000)
        if q + "_exact" in cols:
            ax.plot(x[order], cols[q + "_exact"][order], "-", lw=1.2, color="k", label="exact")
        ax.set_ylabel(q)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8, frameon=False)
        if args.xlim:
            ax.set_xlim(*args.xlim)
    for k in range(n, nrows * ncols):  # unused panels
        axes[k // ncols][k % ncols].axis("off")
    for ax in axes[-1]:
        ax.set_xlabel(args.xcol)
    if n % ncols and nrows > 1:  # odd count: label the x axis of the panel above the gap too
        axes[-2][-1].xaxis.set_tick_params(labelbottom=True)
        axes[-2][-1].set_xlabel(args.xcol)

    title = args.title if args.title is not None else args.csv.rsplit("/", 1)[-1]
    # Comment lines (error norms etc.) form the subtitle; keep it to a readable size.
    sub = comments[:6]
    if len(comments) > 6:
        sub.append(f"... ({len(comments) - 6} more comment lines)")
    fig.suptitle(title + ("\n" + "\n".join(sub) if sub else ""), fontsize=10)
    fig.savefig(args.png, dpi=130)
    print(f"wrote {args.png} ({n} panel{'s' if n != 1 else ''}: {', '.join(quantities)})")


if __name__ == "__main__":
    main()
