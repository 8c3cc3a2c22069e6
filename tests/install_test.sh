#!/usr/bin/env bash
# `cmake --install` into a temporary prefix: the installed binary finds its assets beside itself
# (no source path baked in), prints its version, and runs a scenario by name from there.
set -euo pipefail
build="$1"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
bin="$prefix/bin/walkex"
test -x "$bin"
test -f "$prefix/share/walkex/assets/heap/heap.urdf"
test -f "$prefix/share/walkex/assets/sweeps/nightly_drive.yaml"
if strings "$bin" | grep -q "$(cd "$(dirname "$0")/.." && pwd)/assets"; then
  echo "install_test: the binary holds the source tree's assets path" >&2; exit 1
fi
"$bin" --version | grep -q '^walkex [0-9]'
cd "$prefix"
env -u WALKEX_ASSETS "$bin" run stand_flat --set duration_s=0.5 --no-log --out "$prefix/run" > /dev/null
grep -q '"passed"' "$prefix/run/run.json"
grep -q "\"$prefix/share/walkex/assets/scenarios/stand_flat.yaml\"" "$prefix/run/run.json"
# Moved elsewhere without its assets, it says so.
mkdir -p "$prefix/elsewhere/bin" && cp "$bin" "$prefix/elsewhere/bin/"
if env -u WALKEX_ASSETS "$prefix/elsewhere/bin/walkex" model-info > "$prefix/out" 2>&1; then
  echo "install_test: ran without its assets" >&2; exit 1
fi
grep -q "^walkex: error: no assets: WALKEX_ASSETS is not set" "$prefix/out"
echo "install_test: installed, found its assets, ran stand_flat"
