#!/usr/bin/env bash
# Quick start 2: install what is missing, build, run the whole test suite through ctest.
#   scripts/test.sh [release|debug|asan] [--werror]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=release
for arg in "$@"; do
  case "$arg" in release|debug|asan) preset=$arg ;; esac
done
bash "$root/scripts/setup.sh"
bash "$root/scripts/install-puppeteer.sh"  # the browser test of phasespace serve
bash "$root/scripts/build.sh" "$@"
cd "$root"
# one test per core (CTEST_PARALLEL_LEVEL overrides): the suite is safe to run in parallel, each
# test in its own scratch folder (CI ran the two suites one test at a time before)
exec ctest --preset "$preset" -j"${CTEST_PARALLEL_LEVEL:-$(nproc)}"
