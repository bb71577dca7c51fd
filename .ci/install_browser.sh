#!/usr/bin/env bash
# Install Debian's chromium for the headless-browser test of the recorded HTML page
# (tests/test_viewer.py drives it with Playwright, executable /usr/bin/chromium). No-op when present.
set -euo pipefail

if [ -x /usr/bin/chromium ]; then
    exit 0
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
