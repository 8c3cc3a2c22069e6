#!/usr/bin/env bash
# Builds a fuzz target with clang's libFuzzer (+ ASan/UBSan) and runs it.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS] [TARGET]; TARGET can (the bus decoders, the
# default) or config (machine.yaml, sensors.yaml, terrain specs, the URDF). Exit 77 (skip)
# without clang++.
set -euo pipefail
src=$1 build=$2 seconds=${3:-60} target=${4:-can}
command -v clang++ >/dev/null || { echo "clang++ missing: scripts/install-deps installs clang"; exit 77; }
mkdir -p "$build"
common=(
  "$src"/control/model/src/*.cpp
  "$src"/common/src/*.cpp
)
corpus="$build/corpus-$target"
mkdir -p "$corpus"
case $target in
  can)
    sources=("$src"/tests/fuzz/can_decoder_fuzz.cpp
             "$src"/hw_can/src/{codec,crc8,message_set,candump_log,cannelloni}.cpp
             "$src"/control/interface/src/robot_interface.cpp "${common[@]}")
    ;;
  config)
    sources=("$src"/tests/fuzz/config_fuzz.cpp "$src"/terrain/src/{terrain_spec,soil}.cpp
             "${common[@]}")
    # Seeds: the shipped files, each behind the byte that picks its parser.
    seed() { { printf "\\x$(printf %02x "$1")"; cat "$2"; } > "$corpus/seed-$(basename "$2")"; }
    seed 0 "$src"/assets/heap/machine.yaml
    seed 1 "$src"/assets/heap/sensors.yaml
    for t in "$src"/assets/terrain/*.yaml; do seed 2 "$t"; done
    seed 3 "$src"/assets/heap/heap.urdf
    ;;
  *) echo "run_fuzz.sh: unknown target '$target' (can or config)"; exit 2 ;;
esac
bin="$build/${target}_fuzz"
if [ ! -x "$bin" ] || [ -n "$(find "${sources[@]}" -newer "$bin" 2>/dev/null | head -1)" ]; then
  clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$src"/hw_can/include -I"$src"/control/interface/include -I"$src"/control/model/include \
    -I"$src"/common/include -I"$src"/terrain/include \
    -isystem /usr/include/eigen3 \
    "${sources[@]}" -o "$bin" \
    -lurdfdom_model -lconsole_bridge -ltinyxml2 -lyaml-cpp
fi
# The binary is not where the assets are found beside it (../share/walkex/assets).
export WALKEX_ASSETS="$src/assets"
# libFuzzer's own error exit code is 77, what ctest takes as "skipped": a crash must fail.
# -rss_limit_mb: an input that makes a parser take gigabytes is a finding too.
exec "$bin" -max_total_time="$seconds" -error_exitcode=1 -rss_limit_mb=2048 -print_final_stats=1 "$corpus"
