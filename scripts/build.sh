#!/usr/bin/env bash
# Configures and builds one CMake preset: scripts/build.sh [release|debug|asan] [--werror]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
preset=release
werror=OFF
for arg in "$@"; do
  case "$arg" in
    --werror) werror=ON ;;
    release|debug|asan) preset=$arg ;;
    *) echo "build: unknown argument '$arg' (expected release|debug|asan|--werror)" >&2; exit 2 ;;
  esac
done
cd "$root"
cmake --preset "$preset" -DPHASESPACE_WERROR="$werror" >/dev/null
cmake --build --preset "$preset"
