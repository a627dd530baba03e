#!/usr/bin/env bash
# The test command: installs dependencies if needed, builds, and runs the whole test suite.
# Usage: bash scripts/test.sh [ctest args, e.g. -R eval]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$ROOT/scripts/install_deps.sh"
bash "$ROOT/scripts/build.sh"
BUILD=${TSB_BUILD_DIR:-$ROOT/build}
cd "$BUILD"
ctest --output-on-failure -j "${TSB_JOBS:-$(nproc)}" --timeout 900 "$@"
