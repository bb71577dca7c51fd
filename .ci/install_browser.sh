#!/usr/bin/env bash
# Install Debian's chromium for the browser tests (pytest marker `browser`: tests/viewer/test_recording.py
# drives it with Playwright). The tests use $LEG_PIN_CHROMIUM, default /usr/bin/chromium. No-op when present.
set -euo pipefail

chromium="${LEG_PIN_CHROMIUM:-/usr/bin/chromium}"
if [ -x "$chromium" ]; then
    exit 0
fi
if [ "$chromium" != /usr/bin/chromium ]; then
    echo "install_browser.sh: LEG_PIN_CHROMIUM=$chromium is not an executable (unset it to install /usr/bin/chromium)" >&2
    exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
        exec sudo -n "$0" "$@"
    fi
    echo "install_browser.sh: /usr/bin/chromium is missing and apt needs root (no sudo)" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y chromium
test -x /usr/bin/chromium
