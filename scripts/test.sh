#!/usr/bin/env bash
# Builds everything with warnings as errors and runs every test (ctest). Called by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$jobs"
ctest --preset ci -j "$jobs"
