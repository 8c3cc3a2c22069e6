"""What the walkex plot scripts share: matplotlib without a display, and files written whole."""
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
