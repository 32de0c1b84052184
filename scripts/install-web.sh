#!/usr/bin/env bash
# Installs what the replay viewer (web/, docs/viewer.md) needs beyond install-deps.sh, on Debian 12, as root:
# Debian's chromium (for the headless browser test) when missing, then the locked npm packages in web/
# (three, esbuild, playwright-core). No browser is downloaded: playwright-core drives /usr/bin/chromium.
# Idempotent. After it, re-run cmake: the build then bundles the viewer into <build>/share/oms/viewer.js.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

if ! command -v node > /dev/null || ! command -v npm > /dev/null; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-web: node and npm are needed (Debian: apt-get install nodejs npm, as root)" >&2
    exit 1
  fi
  echo "install-web: installing nodejs and npm"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends nodejs npm
fi
if [ ! -x /usr/bin/chromium ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-web: chromium is missing (apt-get install chromium, as root); the browser test will be skipped" >&2
  else
  echo "install-web: installing chromium"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium
  fi
else
  echo "install-web: chromium present ($(/usr/bin/chromium --version 2>/dev/null | head -1))"
fi
cd "$here/web"
# esbuild's install script only checks its platform binary, which npm installs as an optional dependency
# npm ci starts from an empty node_modules: skip it when the installed tree is newer than the lock file
if [ -f node_modules/.package-lock.json ] && [ node_modules/.package-lock.json -nt package-lock.json ]; then
  echo "install-web: web/node_modules is up to date"
else
  npm ci --no-audit --no-fund
fi
node build.mjs
echo "install-web: done (web/node_modules, web/dist/viewer.js)"
