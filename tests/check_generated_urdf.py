#!/usr/bin/env python3
"""Regenerates the URDF and compares it with the committed one (usage: SOURCE_DIR OUT_FILE).
Exits 77 (skipped) without python3-yaml: the generator is a developer tool, not a build step."""
import pathlib
import subprocess
import sys

try:
    import yaml  # noqa: F401
except ImportError:
    print("SKIP: python3 has no yaml module (apt install python3-yaml)")
    sys.exit(77)

src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
subprocess.run([sys.executable, str(src / "scripts/gen_heap_urdf.py"), "--out", str(out)], check=True)
if out.read_text() != (src / "assets/heap/heap.urdf").read_text():
    print("assets/heap/heap.urdf is stale: run python3 scripts/gen_heap_urdf.py")
    sys.exit(1)
print("heap.urdf matches its generator")
