#!/usr/bin/env bash
# Builds a fuzz target with clang's libFuzzer (+ ASan/UBSan) and runs it.
# Usage: run_fuzz.sh SOURCE_DIR BUILD_DIR [SECONDS] [TARGET]; TARGET can (the bus decoders, the
# default), config (machine.yaml, sensors.yaml, controller.yaml, planner.yaml, scenarios, sweep
# files, terrain specs, the URDF) or plan (plan.csv, plan_nodes.json, plan.json). Exit 77 (skip)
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
             "$src"/control/src/controller_config.cpp "$src"/plan/src/planner_config.cpp
             "$src"/harness/src/{scenario,pass_limit}.cpp "$src"/harness/src/sweep/sweep_spec.cpp
             "${common[@]}")
    # Seeds: the shipped files, each behind the byte that picks its parser.
    seed() { { printf "\\x$(printf %02x "$1")"; cat "$2"; } > "$corpus/seed-$(basename "$2")"; }
    seed 0 "$src"/assets/heap/machine.yaml
    seed 1 "$src"/assets/heap/sensors.yaml
    for t in "$src"/assets/terrain/*.yaml; do seed 2 "$t"; done
    seed 3 "$src"/assets/heap/heap.urdf
    seed 4 "$src"/assets/heap/controller.yaml
    seed 5 "$src"/assets/plan/planner.yaml
    for t in "$src"/assets/scenarios/*.yaml; do seed 6 "$t"; done
    for t in "$src"/assets/sweeps/*.yaml; do seed 7 "$t"; done
    ;;
  plan)
    sources=("$src"/tests/fuzz/plan_fuzz.cpp "$src"/harness/src/saved_plan.cpp
             "$src"/plan/src/plan_file.cpp "$src"/control/interface/src/reference.cpp
             "${common[@]}")
    # Seeds: a shipped maneuver's plan (WALKEX: the CLI, set by CTest), cut to its first 40
    # samples with plan.json's duration to match; without the CLI, an empty corpus.
    if [ -n "${WALKEX:-}" ] && [ -z "$(ls -A "$corpus")" ]; then
      "$WALKEX" plan plan_drive_crab --out "$build/plan-seed" >/dev/null 2>&1 || true
      if [ -f "$build/plan-seed/plan.csv" ]; then
        head -41 "$build/plan-seed/plan.csv" > "$build/plan-seed/cut.csv"
        /usr/bin/python3 - "$build/plan-seed" <<'PY'
import json, sys
d = sys.argv[1]
j = json.load(open(d + "/plan.json"))
rows = open(d + "/cut.csv").read().splitlines()[1:]
j["duration_s"] = float(rows[-1].split(",")[0]) - float(rows[0].split(",")[0])
json.dump(j, open(d + "/cut.json", "w"))
PY
        { printf '\x00'; cat "$build/plan-seed/cut.csv"; } > "$corpus/seed-plan.csv"
        { printf '\x01'; cat "$build/plan-seed/plan_nodes.json"; } > "$corpus/seed-plan_nodes.json"
        { printf '\x02'; cat "$build/plan-seed/cut.json"; printf '\n=====\n'
          cat "$build/plan-seed/cut.csv"; } > "$corpus/seed-plan.json"
      fi
    fi
    ;;
  *) echo "run_fuzz.sh: unknown target '$target' (can, config or plan)"; exit 2 ;;
esac
bin="$build/${target}_fuzz"
if [ ! -x "$bin" ] || [ -n "$(find "${sources[@]}" -newer "$bin" 2>/dev/null | head -1)" ]; then
  clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
    -I"$src"/hw_can/include -I"$src"/control/interface/include -I"$src"/control/model/include \
    -I"$src"/common/include -I"$src"/terrain/include -I"$src"/control/include \
    -I"$src"/plan/include -I"$src"/harness/include -I"$src"/twin/include \
    -DWALKEX_FUZZ_ASSETS="\"$src/assets\"" \
    -isystem /usr/include/eigen3 \
    "${sources[@]}" -o "$bin" \
    -lurdfdom_model -lconsole_bridge -ltinyxml2 -lyaml-cpp
fi
# A leak inside urdfdom itself is not ours (lsan.supp says which); every other one still fails.
export LSAN_OPTIONS="suppressions=$src/tests/fuzz/lsan.supp:print_suppressions=0"
# The binary is not where the assets are found beside it (../share/walkex/assets).
export WALKEX_ASSETS="$src/assets"
# libFuzzer's own error exit code is 77, what ctest takes as "skipped": a crash must fail.
# -rss_limit_mb: an input that makes a parser take gigabytes is a finding too.
exec "$bin" -max_total_time="$seconds" -error_exitcode=1 -rss_limit_mb=2048 -print_final_stats=1 "$corpus"
