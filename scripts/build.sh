#!/usr/bin/env bash
# Installs the dependencies (Debian packages, and the viewer's npm packages) and builds oms in ./build (Release).
# Extra arguments are passed to the CMake configure step, e.g. -DOMS_WERROR=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
# the replay viewer's browser libraries and Chromium (docs/viewer.md); OMS_NO_WEB=1 builds without them
if [ "${OMS_NO_WEB:-0}" != 1 ]; then bash scripts/install-web.sh; fi
cmake -S . -B "${OMS_BUILD_DIR:-build}" -G Ninja -DCMAKE_BUILD_TYPE="${OMS_BUILD_TYPE:-Release}" "$@"
cmake --build "${OMS_BUILD_DIR:-build}" -j "$(nproc)"
