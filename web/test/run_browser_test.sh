#!/usr/bin/env bash
# CTest `viewer.browser` (label browser): makes two replay reports with the oms program — a controlled push in the
# simulator and a synthetic 10-minute 1 kHz log — and checks them in headless Chromium (browser_check.mjs).
# Artifacts in BUILD_DIR/viewer-test/: push.html, long.html, replay.png (the screenshot).
# Exit 77 (CTest: skipped) when /usr/bin/chromium or web/node_modules is missing: scripts/install-web.sh adds them.
#   run_browser_test.sh OMS_PROGRAM BUILD_DIR
set -euo pipefail
oms=${1:?usage: run_browser_test.sh OMS_PROGRAM BUILD_DIR}
build=${2:?usage: run_browser_test.sh OMS_PROGRAM BUILD_DIR}
web=$(cd "$(dirname "$0")/.." && pwd)

# OMS_REQUIRE_BROWSER=1 (CI) turns a skip into a failure: there the browser must be set up
skip=77
if [ "${OMS_REQUIRE_BROWSER:-0}" = 1 ]; then skip=1; fi
if [ ! -x "${OMS_CHROMIUM:-/usr/bin/chromium}" ]; then
  echo "viewer.browser: SKIP: no ${OMS_CHROMIUM:-/usr/bin/chromium} (run scripts/install-web.sh)"
  exit $skip
fi
if [ ! -d "$web/node_modules/playwright-core" ] || ! command -v node > /dev/null; then
  echo "viewer.browser: SKIP: no node or $web/node_modules (run scripts/install-web.sh)"
  exit $skip
fi
bundle=$build/share/oms/viewer.js
if [ ! -s "$bundle" ]; then
  echo "viewer.browser: FAIL: $bundle is missing although web/node_modules is there: re-run cmake and build"
  exit 1
fi

out=$build/viewer-test
rm -rf "$out"
mkdir -p "$out"

# without a bundle: one clear line, exit 1, no file
if OMS_VIEWER_BUNDLE=$out/none.js "$oms" replay /dev/null --html "$out/none.html" 2> "$out/none.err"; then
  echo "viewer.browser: FAIL: oms replay without a bundle succeeded"
  exit 1
fi
if ! grep -q "viewer bundle not built: run scripts/install-web.sh" "$out/none.err" || [ -e "$out/none.html" ]; then
  echo "viewer.browser: FAIL: oms replay without a bundle: expected one clear line and no file, got: $(cat "$out/none.err")"
  exit 1
fi
echo "PASS no bundle: $(cat "$out/none.err")"

# a real run: the controlled push of the README, through the simulator
"$oms" push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world exact --log "$out/push.jsonl" --json > /dev/null
"$oms" replay "$out/push.jsonl" --html "$out/push.html" --json

# a 10-minute 1 kHz log (synthetic, the simulator's format, with estimate and alert streams); the log itself is
# large (~230 MB) and removed once the report is made
node "$web/test/make_long_log.mjs" "$out/long.jsonl" 600
start_ms=$(($(date +%s%N) / 1000000))
"$oms" replay "$out/long.jsonl" --html "$out/long.html" --json
echo "oms replay of the 10-minute log took $(($(date +%s%N) / 1000000 - start_ms)) ms"
rm -f "$out/long.jsonl"

node "$web/test/browser_check.mjs" --report "$out/push.html" --report "$out/long.html" --screenshot "$out/replay.png" \
  --max-mb 20
