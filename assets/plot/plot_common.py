"""What the walkex plot scripts share: matplotlib without a display, and files written whole."""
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
