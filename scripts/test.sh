#!/usr/bin/env bash
# The whole test suite: set-up, then the C++ tests (CTest) and the Python tests (pytest).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cmake -S . -B build/ctest -G Ninja -DCMAKE_BUILD_TYPE=Release -DBIXELS_TESTS=ON >/dev/null
cmake --build build/ctest
ctest --test-dir build/ctest --output-on-failure
.venv/bin/python -m pytest "$@"
