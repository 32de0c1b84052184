#!/usr/bin/env bash
# Coverage-guided fuzzing of oms's parsers with libFuzzer, AddressSanitizer and UBSan (Debian's clang and
# libclang-rt-14-dev: apt-get install clang libclang-rt-14-dev). docs/faults.md, "Bad input", says what each
# harness asks. Usage:
#   bash scripts/fuzz.sh [SECONDS]              the action language (default 600 s), as before
#   bash scripts/fuzz.sh TARGET [SECONDS]       one harness: action_language object_yaml scenario_yaml oms_log
#                                               mit_push estimate_store
#   bash scripts/fuzz.sh all [SECONDS]          every harness in turn, SECONDS each
# Builds the instrumented library and the harnesses in build-fuzz (CMake, -DOMS_BUILD_FUZZ=ON), runs each on a copy
# of its kept corpus fuzz/corpus/TARGET, and fails on any crash, hang (> 2 s on one input), leak, uncaught
# exception or sanitizer report. New inputs found stay in build-fuzz/corpus/TARGET (add the interesting ones to
# fuzz/corpus by hand). Exits 1 on a finding, 2 on bad usage.
set -euo pipefail
cd "$(dirname "$0")/.."
all_targets="action_language object_yaml scenario_yaml oms_log mit_push estimate_store"
target=action_language
if [ $# -ge 1 ] && ! [[ "$1" =~ ^[0-9]+$ ]]; then target=$1; shift; fi
seconds=${1:-600}
[[ "$seconds" =~ ^[0-9]+$ ]] || { echo "fuzz: SECONDS must be a whole number, got '$seconds'" >&2; exit 2; }
if [ "$target" = all ]; then
  targets=$all_targets
elif [[ " $all_targets " == *" $target "* ]]; then
  targets=$target
else
  echo "fuzz: unknown target '$target' (one of: $all_targets, all)" >&2
  exit 2
fi
command -v clang++ >/dev/null || { echo "fuzz: clang++ is needed (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }

out=build-fuzz
cmake -S . -B "$out" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g" \
  -DOMS_BUILD_FUZZ=ON -DOMS_BUILD_TESTS=OFF -DOMS_BUILD_BENCH=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$out" -j "$(nproc)" --target $(for t in $targets; do echo "${t}_fuzz"; done) >/dev/null

# the largest input each harness is given: a sentence, a YAML file, a log, an HDF5 file, a SQLite file [bytes]
max_len() {
  case $1 in
    action_language) echo 600 ;;
    object_yaml|scenario_yaml) echo 4096 ;;
    oms_log) echo 16384 ;;
    mit_push|estimate_store) echo 32768 ;;
  esac
}

status=0
for t in $targets; do
  mkdir -p "$out/corpus/$t"
  cp -n fuzz/corpus/"$t"/* "$out/corpus/$t/" 2>/dev/null || true
  log="$out/$t.log"
  set +e
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$out/fuzz/${t}_fuzz" -max_total_time="$seconds" -timeout=2 -max_len="$(max_len "$t")" -artifact_prefix="$out/$t-" \
    -print_final_stats=1 "$out/corpus/$t" >"$log" 2>&1
  s=$?
  set -e
  grep -E "^#[0-9]+ +(DONE|INITED)|stat::number_of_executed_units|ERROR|SUMMARY" "$log" || true
  grep -q "^Done [0-9]* runs" "$log" || s=1
  if [ "$s" -eq 0 ]; then
    echo "fuzz $t: no crash, hang, leak or sanitizer report in ${seconds} s ($(grep -o '^Done [0-9]* runs' "$log"))"
  else
    echo "fuzz $t: FINDING (see $log and $out/$t-*)"
    status=1
  fi
done
exit "$status"
