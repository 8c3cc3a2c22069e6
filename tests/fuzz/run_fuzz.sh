#!/usr/bin/env bash
# Builds the CAN decoder fuzz target with clang's libFuzzer (+ ASan/UBSan) and runs it.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS]. Exit 77 (skip) without clang++.
set -euo pipefail
src=$1 build=$2 seconds=${3:-60}
command -v clang++ >/dev/null || { echo "clang++ missing: scripts/install-deps installs clang"; exit 77; }
mkdir -p "$build"
sources=(
  "$src"/tests/fuzz/can_decoder_fuzz.cpp
  "$src"/hw_can/src/{codec,crc8,message_set,candump_log,cannelloni}.cpp
  "$src"/control/interface/src/robot_interface.cpp
  "$src"/control/model/src/*.cpp
  "$src"/common/src/*.cpp
)
bin="$build/can_decoder_fuzz"
if [ ! -x "$bin" ] || [ -n "$(find "${sources[@]}" -newer "$bin" 2>/dev/null | head -1)" ]; then
  clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$src"/hw_can/include -I"$src"/control/interface/include -I"$src"/control/model/include \
    -I"$src"/common/include \
    -isystem /usr/include/eigen3 \
    "${sources[@]}" -o "$bin" \
    -lurdfdom_model -lconsole_bridge -ltinyxml2 -lyaml-cpp
fi
mkdir -p "$build/corpus"
# The binary is not where the assets are found beside it (../share/walkex/assets).
export WALKEX_ASSETS="$src/assets"
# libFuzzer's own error exit code is 77, what ctest takes as "skipped": a crash must fail.
exec "$bin" -max_total_time="$seconds" -error_exitcode=1 -print_final_stats=1 "$build/corpus"
