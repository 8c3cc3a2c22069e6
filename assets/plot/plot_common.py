"""What the walkex plot scripts share: matplotlib without a display, and files written whole."""
import argparse
import csv
import os
import sys


def pyplot():
    """matplotlib.pyplot on the Agg backend, or None (with one line on stderr) when missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("walkex plot: matplotlib is missing (apt install python3-matplotlib)", file=sys.stderr)
        return None
    return plt


def save(fig, out, name):
    """fig as OUT/NAME, through a temporary name: a reader never sees half a file."""
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=100)
    os.replace(path + ".tmp.png", path)
    return path


def read_columns(path, first, what):
    """A walkex CSV (log.csv, plan.csv) as {column: [floats]}; ValueError with one line
    (path:line) for a missing file, another header, a row cut short or a cell that is no number."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    except OSError as e:
        raise ValueError(f"{path}: cannot be read ({e.strerror})")
    if not rows or first not in rows[0]:
        raise ValueError(f"{path}:1: expected a walkex {what} header")
    header = rows[0]
    cols = {name: [] for name in header}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{n}: expected {len(header)} values, got {len(row)} (a log cut short?)")
        for name, cell in zip(header, row):
            try:
                cols[name].append(float(cell))
            except ValueError:
                raise ValueError(f"{path}:{n}: {name}: '{cell}' is not a number")
    if not cols[first]:
        raise ValueError(f"{path}: no rows")
    return cols


def command_line(doc, folder, what, load):
    """The scripts' command line, FOLDER [--out OUT]: matplotlib, the folder's data by
    load(FOLDER) (a ValueError is one line on stderr) and OUT (default FOLDER/plots) made.
    Returns (data, out, plt), or the exit code: 2 bad input, 3 matplotlib missing."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument(folder, help=f"a walkex {folder} folder ({what})")
    p.add_argument("--out", help=f"output folder (default {folder.upper()}/plots)")
    a = p.parse_args()
    plt = pyplot()
    if plt is None:
        return 3
    d = getattr(a, folder)
    try:
        data = load(d)
    except ValueError as e:
        print(f"walkex plot: {e}", file=sys.stderr)
        return 2
    out = a.out or os.path.join(d, "plots")
    os.makedirs(out, exist_ok=True)
    return data, out, plt
