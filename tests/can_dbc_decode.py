#!/usr/bin/python3
"""Decodes a candump -l log with DBC files through python3-canmatrix, for the DBC export test.

    can_dbc_decode.py BUS0.dbc BUS1.dbc LOG   → JSON on stdout, one object per frame:
    {"bus", "id", "name", "length", "cycle_ms", "sender", "signals": {name: value}}
Exit 2 when canmatrix is missing.
"""
import json
import sys

try:
    import canmatrix
    import canmatrix.formats
except ImportError:
    print("python3-canmatrix missing: scripts/install-deps installs it", file=sys.stderr)
    sys.exit(2)


def main():
    dbs = [canmatrix.formats.loadp_flat(p) for p in sys.argv[1:3]]
    out = []
    with open(sys.argv[3]) as log:
        for line in log:
            _, iface, frame = line.split()
            bus = int(iface[len("can"):])
            ident, data = frame.split("#")
            f = dbs[bus].frame_by_id(canmatrix.ArbitrationId(int(ident, 16)))
            if f is None:
                out.append({"bus": bus, "id": int(ident, 16), "name": None})
                continue
            decoded = f.decode(bytearray.fromhex(data))
            out.append({
                "bus": bus, "id": int(ident, 16), "name": f.name, "length": f.size,
                "cycle_ms": f.cycle_time, "sender": list(f.transmitters),
                "signals": {k: float(v.phys_value) for k, v in decoded.items()},
            })
    json.dump(out, sys.stdout)


if __name__ == "__main__":
    main()
