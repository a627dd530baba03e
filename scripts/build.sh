#!/usr/bin/env bash
# Configures and builds the_sean_bench in build/ (Release). Usage: scripts/build.sh [extra cmake args]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${TSB_BUILD_DIR:-$ROOT/build}
JOBS=${TSB_JOBS:-$(nproc)}
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$BUILD" -j "$JOBS"
