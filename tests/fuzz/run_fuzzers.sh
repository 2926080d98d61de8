#!/usr/bin/env bash
# Fuzzes every target in tests/fuzz for a fixed time each (libFuzzer + ASan + UBSan, clang-14) and prints
# executions/s, coverage and findings per target (docs/reliability.md "Fuzzing").
#   tests/fuzz/run_fuzzers.sh [-t SECONDS] [-b BUILD_DIR] [--no-build] [--merge] [TARGET...]
#     -t SECONDS   time per target (default 60)
#     -b DIR       the fuzz build dir (default build-fuzz), configured here with -DROTAMAG_FUZZ=ON
#     --no-build   use the binaries as built
#     --shapes     first run each YAML target once over the shape mutants of its seeds (shape_mutants.py: every
#                  value replaced by a list, a map, a word, a null, an edge number), then fuzz
#     --merge      afterwards, write the minimised grown corpus of each target to DIR/fuzz-merged/<target>
#                  (to review and copy into tests/fuzz/corpus/<target> by hand)
#     TARGET...    a subset (names as in tests/fuzz/corpus), default all
# The grown corpora stay in DIR/fuzz-corpus/<target> (seeded from tests/fuzz/corpus/<target>); a finding's input
# is written to DIR/fuzz-artifacts/<target>/. Exit status 1 if any target found something.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds=60
build="$here/build-fuzz"
do_build=1
merge=0
shapes=0
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -t) seconds="$2"; shift 2 ;;
    -b) build="$(realpath -m "$2")"; shift 2 ;;
    --no-build) do_build=0; shift ;;
    --merge) merge=1; shift ;;
    --shapes) shapes=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [[ ${#targets[@]} -eq 0 ]]; then
  mapfile -t targets < <(cd "$here/tests/fuzz/corpus" && ls -d */ | tr -d /)
fi

if [[ $do_build -eq 1 ]]; then
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
    -DROTAMAG_FUZZ=ON -DROTAMAG_BUILD_BENCHMARKS=OFF "${launcher[@]}" >/dev/null
  ninja -C "$build" -j"${ROTAMAG_FUZZ_JOBS:-1}" "${targets[@]/#/fuzz_}"
fi

# Every run writes its input to a file: a tmpfs keeps that off the disk. Removed on exit.
scratch_root=/dev/shm
[[ -w $scratch_root ]] || scratch_root="${TMPDIR:-/tmp}"
scratch="$(mktemp -d "$scratch_root/rotamag_fuzz_run.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT

export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:symbolize=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
found=0
rows=()
shape_rows=()
is_yaml() { case "$1" in coil_setpoint|magnet_setpoint|planner_goal|magnet_task|dipole_csv) return 1 ;; esac; return 0; }
if [[ $shapes -eq 1 ]]; then
  yaml_targets=()
  for t in "${targets[@]}"; do is_yaml "$t" && yaml_targets+=("$t"); done
  rm -rf "$build/fuzz-shapes"
  python3 "$here/tests/fuzz/shape_mutants.py" "$here/tests/fuzz/corpus" "$build/fuzz-shapes" "${yaml_targets[@]}"
  mkdir -p "$build/fuzz-logs" "$build/fuzz-artifacts"
  for t in "${yaml_targets[@]}"; do
    mkdir -p "$build/fuzz-artifacts/$t"
    # -runs=0: every mutant once, no fuzzing; the first finding stops the target.
    if TMPDIR="$scratch" "$build/fuzz/fuzz_$t" -runs=0 -timeout=10 -artifact_prefix="$build/fuzz-artifacts/$t/" \
        "$build/fuzz-shapes/$t" >"$build/fuzz-logs/$t.shapes.log" 2>&1; then
      shape_rows+=("$(printf '%-18s shapes: %5s mutants, nothing' "$t" "$(ls "$build/fuzz-shapes/$t" | wc -l)")")
    else
      found=1
      what=$(grep -m1 -oP '(FUZZ FINDING: .*|ERROR: \S+Sanitizer: \S+|runtime error: .*|ERROR: libFuzzer: \S+)' \
        "$build/fuzz-logs/$t.shapes.log" || echo "failed")
      shape_rows+=("$(printf '%-18s shapes: FOUND: %s (%s)' "$t" "${what:0:100}" "$build/fuzz-logs/$t.shapes.log")")
    fi
  done
fi
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  corpus="$build/fuzz-corpus/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz-logs/$t.log"
  mkdir -p "$(dirname "$log")"
  dict=()
  is_yaml "$t" && dict=(-dict="$here/tests/fuzz/yaml.dict")  # not for bytes -> fields, nor the CSV
  echo "== fuzz_$t for ${seconds} s" >&2
  set +e
  TMPDIR="$scratch" "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 "${dict[@]}" \
    -artifact_prefix="$artifacts/" "$corpus" "$here/tests/fuzz/corpus/$t" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -oP '^stat::number_of_executed_units:\s*\K[0-9]+' "$log" | tail -1)
  secs=$(grep -oP '^stat::average_exec_per_sec:\s*\K[0-9]+' "$log" | tail -1)
  cov=$(grep -oP 'cov: \K[0-9]+' "$log" | tail -1)
  ft=$(grep -oP 'ft: \K[0-9]+' "$log" | tail -1)
  corp=$(grep -oP 'corp: \K[0-9]+' "$log" | tail -1)
  if [[ $rc -ne 0 ]]; then
    found=1
    what=$(grep -m1 -oP '(FUZZ FINDING: .*|ERROR: \S+Sanitizer: \S+|runtime error: .*|ERROR: libFuzzer: \S+)' "$log" || echo "exit $rc")
    art=$(grep -oP 'Test unit written to \K\S+' "$log" | tail -1)
    result="FOUND: ${what:0:90} -> ${art:-see $log}"
  else
    result="nothing"
  fi
  rows+=("$(printf '%-18s %10s %8s %6s %7s %6s  %s' "$t" "${runs:-?}" "${secs:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result")")
  if [[ $merge -eq 1 && $rc -eq 0 ]]; then
    rm -rf "$build/fuzz-merged/$t" && mkdir -p "$build/fuzz-merged/$t"
    TMPDIR="$scratch" "$bin" -merge=1 -timeout=10 "$build/fuzz-merged/$t" "$here/tests/fuzz/corpus/$t" "$corpus" \
      >"$build/fuzz-logs/$t.merge.log" 2>&1 || true
  fi
done

printf '\nlibFuzzer + ASan + UBSan, %s s per target (%s)\n' "$seconds" "$(clang++-14 --version | head -1)"
printf '%-18s %10s %8s %6s %7s %6s  %s\n' target runs exec/s cov ft corpus findings
printf '%s\n' "${rows[@]}"
if [[ ${#shape_rows[@]} -gt 0 ]]; then
  printf '\nshape pass (every seed value replaced by a list, a map, a word, a null, an edge number; run once each)\n'
  printf '%s\n' "${shape_rows[@]}"
fi
exit $found
