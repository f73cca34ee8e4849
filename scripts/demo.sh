#!/usr/bin/env bash
# Quick start 1: install what is missing, build Release, run the main job into output/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh" release
cd "$root"
exec "$root/build/release/bin/phasespace" demo "$@"
