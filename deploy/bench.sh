#!/usr/bin/env bash
# The one bench command: installs what is missing, builds only what the bench runs (the services and the bench,
# not the test suite), flies the simulated ch.2 scenario (seed figs 6-8) in open and closed loop and shows the
# table and the picture.
#   deploy/bench.sh                  # first look: deploy/scenarios/ch2_first_look.yaml (235 s of model time) on the
#                                    # simulated clock (--sim-clock): ~2 min of flight on 2 cores
#   deploy/bench.sh --full           # the full seed scenario: deploy/scenarios/ch2.yaml on the wall clock, ~8 min
#   deploy/bench.sh --full --sim-clock                 # the same, in lock-step as fast as the machine computes it
#   deploy/bench.sh --scenario deploy/scenarios/ch2_first_look.yaml    # the first look paced by the wall clock
#   deploy/bench.sh --full --viscosity-scale 1.15      # a mismatched fluid needs the full one's re-centring
#   deploy/bench.sh --rig magnet --sim-clock           # the magnet bench (seed ch.4-5, its own scenario)
#   BUILD_DIR=build-x OUT_DIR=/tmp/b JOBS=1 deploy/bench.sh --duration-scale 0.2
# Every other argument goes to rotamag-bench (--scenario FILE, --domain N, --sim-clock, --device FILE, ...;
# docs/bench.md). The build tree is the one deploy/test.sh uses (default build/, same configuration), so the test
# suite later builds only the rest. Each phase is stamped with the time since the start.
set -euo pipefail

SOURCE_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-build}"
OUT_DIR="${OUT_DIR:-bench-out}"
JOBS="${JOBS:-$(nproc)}"
cd "$SOURCE_DIR"

stamp() { printf '[bench] %s (+%d:%02d) %s\n' "$(date +%T)" $((SECONDS / 60)) $((SECONDS % 60)) "$*"; }

# --full is ours; the scenario and the targets follow from the rig and from --device.
full=0 magnet=0 scenario_given=0 device=0 viscosity=0 sim_clock=0
args=()
prev=""
for a in "$@"; do
  case "$a" in
    --full) full=1; prev=""; continue ;;
    --rig=magnet) magnet=1 ;;
    --scenario|--scenario=*) scenario_given=1 ;;
    --device|--device=*) device=1 ;;
    --viscosity-scale|--viscosity-scale=*) viscosity=1 ;;
    --sim-clock) sim_clock=1 ;;
  esac
  if [ "$prev" = "--rig" ] && [ "$a" = "magnet" ]; then magnet=1; fi
  args+=("$a")
  prev="$a"
done
if [ "$full" -eq 1 ] && { [ "$magnet" -eq 1 ] || [ "$scenario_given" -eq 1 ]; }; then
  echo "[bench] --full picks the coil rig's deploy/scenarios/ch2.yaml: not with --rig magnet or --scenario" >&2
  exit 2
fi
if [ "$magnet" -eq 0 ] && [ "$scenario_given" -eq 0 ]; then
  if [ "$full" -eq 1 ]; then
    args+=(--scenario deploy/scenarios/ch2.yaml)
  else
    # The simulated clock: the same physics as paced (docs/decisions.md "Simulated clock"), whatever else the
    # machine is doing, and about twice as fast as the wall clock on two cores.
    args+=(--scenario deploy/scenarios/ch2_first_look.yaml)
    if [ "$sim_clock" -eq 0 ]; then args+=(--sim-clock); fi
    if [ "$viscosity" -eq 1 ]; then
      echo "[bench] note: the first look has no re-centring between the figures; a fluid the planner does not know" \
           "can carry the device out of the cameras' view before the closed loop: add --full"
    fi
  fi
fi

stamp "setup: deploy/setup.sh"
bash deploy/setup.sh
stamp "setup done"

# The executables rotamag-bench starts (deploy/bench.compose.yaml; the magnet rig's bench_magnet.compose.yaml;
# the `rotamag` CLI calibrates a --device). `cmake --build "$BUILD_DIR"` builds everything else.
TARGETS=(rotamag-bench rotamag-scenario rotamag-plant-sim rotamag-coil-drive rotamag-localization rotamag-field-planner)
if [ "$magnet" -eq 1 ]; then TARGETS+=(rotamag-motor-drive rotamag-magnet-scenario); fi
if [ "$device" -eq 1 ]; then TARGETS+=(rotamag); fi

stamp "configuring and building in $BUILD_DIR: ${TARGETS[*]}"
cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j"$JOBS" --target "${TARGETS[@]}"
stamp "build done"

stamp "running the bench (output in $OUT_DIR): rotamag-bench ${args[*]}"
rm -f "$OUT_DIR/summary.md" "$OUT_DIR/summary.json" "$OUT_DIR/bench.png"   # never show an older run's
status=0
"$BUILD_DIR/bin/rotamag-bench" --out "$OUT_DIR" "${args[@]}" || status=$?

echo
if [ -f "$OUT_DIR/summary.md" ]; then
  cat "$OUT_DIR/summary.md"
  echo
fi
if [ -f "$OUT_DIR/bench.png" ]; then
  stamp "picture: $(cd "$OUT_DIR" && pwd)/bench.png"
fi
if [ -f "$OUT_DIR/summary.md" ] && [ "$magnet" -eq 0 ] && [ "$scenario_given" -eq 0 ] && [ "$full" -eq 0 ]; then
  echo "[bench] that was the first look (simulated clock); deploy/bench.sh --full flies the whole seed scenario (ch2.yaml, ~8 min, paced)"
fi
if [ "$status" -ne 0 ]; then
  echo "[bench] FAILED with exit code $status (see the prefixed log above)" >&2
fi
exit "$status"
