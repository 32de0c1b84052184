#!/usr/bin/env bash
# Coverage-guided fuzzing of the action-language parser with libFuzzer, AddressSanitizer and UBSan (Debian's clang
# and libclang-rt-14-dev: apt-get install clang libclang-rt-14-dev). Usage:
#   bash scripts/fuzz.sh [SECONDS]      (default 600)
# Builds build-fuzz/action_language_fuzz, runs it on a copy of the kept corpus fuzz/corpus/action_language for
# SECONDS, and fails on any crash, hang (> 2 s on one input), leak or sanitizer report. New inputs it finds stay in
# build-fuzz/corpus (add the interesting ones to fuzz/corpus by hand).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}
out=build-fuzz
mkdir -p "$out/corpus"
command -v clang++ >/dev/null || { echo "fuzz: clang++ is needed (apt-get install clang libclang-rt-14-dev)" >&2; exit 1; }
# the parser and what it links: the catalog and the association map (for the object names), so the models and the
# mechanics under them, and the YAML reader
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -Iinclude -Isrc -isystem /usr/include/eigen3 \
  fuzz/action_language_fuzz.cc src/frontend/action_language.cc src/geometry/*.cc src/mechanics/*.cc src/models/*.cc \
  -lyaml-cpp -o "$out/action_language_fuzz"
cp -n fuzz/corpus/action_language/* "$out/corpus/" 2>/dev/null || true
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$out/action_language_fuzz" -max_total_time="$seconds" -timeout=2 -max_len=600 -artifact_prefix="$out/" -print_final_stats=1 \
  "$out/corpus" 2>&1 | tee "$out/fuzz.log" | grep -E "^#[0-9]+ +(DONE|INITED)|stat::|ERROR|SUMMARY" || true
# libFuzzer exits non-zero on a finding; with tee the status is PIPESTATUS
status=${PIPESTATUS[0]}
grep -q "^Done [0-9]* runs" "$out/fuzz.log" || status=1
[ "$status" -eq 0 ] && echo "fuzz: no crash, hang, leak or sanitizer report in ${seconds} s ($(grep -o '^Done [0-9]* runs' "$out/fuzz.log"))"
exit "$status"
