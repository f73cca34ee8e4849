#!/usr/bin/env bash
# puppeteer-core from npm into build/puppeteer, for the ServeInTheBrowser test (which drives
# Debian's chromium with it). Does nothing when it is there; says so and goes on when npm or
# the registry is not there (the test then fails, naming what is missing).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dir="$root/build/puppeteer"
[ -d "$dir/node_modules/puppeteer-core" ] && exit 0
if ! command -v npm >/dev/null; then
  echo "setup: npm not found; the browser test of phasespace serve needs puppeteer-core in $dir" >&2
  exit 0
fi
mkdir -p "$dir"
(cd "$dir" && npm install --silent --no-audit --no-fund puppeteer-core@24 >/dev/null 2>&1) ||
  echo "setup: npm install puppeteer-core failed; the browser test of phasespace serve will fail" >&2
exit 0
