#!/usr/bin/env bash
# Installs the dependencies (Debian packages) and builds oms in ./build (Release).
# Extra arguments are passed to the CMake configure step, e.g. -DOMS_WERROR=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B "${OMS_BUILD_DIR:-build}" -G Ninja -DCMAKE_BUILD_TYPE="${OMS_BUILD_TYPE:-Release}" "$@"
cmake --build "${OMS_BUILD_DIR:-build}" -j "$(nproc)"
