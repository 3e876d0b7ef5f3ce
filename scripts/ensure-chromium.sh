#!/usr/bin/env bash
# Makes sure a Chromium for the browser tests exists: $CHROMIUM_PATH, or Debian's /usr/bin/chromium.
# Installs Debian's `chromium` package when missing and we are root; otherwise names the package.
set -euo pipefail
bin="${CHROMIUM_PATH:-/usr/bin/chromium}"
if [ -x "$bin" ]; then exit 0; fi
if [ "$(id -u)" = "0" ] && command -v apt-get >/dev/null; then
  echo "chromium not found at $bin: installing Debian package 'chromium' (apt-get install -y chromium)" >&2
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) >&2 || {
    echo "error: could not install the Debian package 'chromium'; install it (apt-get install chromium) or set CHROMIUM_PATH" >&2
    exit 1
  }
  exit 0
fi
echo "error: the browser tests need Chromium: install the Debian package 'chromium' (sudo apt-get install chromium) or set CHROMIUM_PATH to a Chromium binary" >&2
exit 1
