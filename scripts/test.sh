#!/usr/bin/env bash
# The whole test suite: set-up; the C++ tests (CTest) in a release build and again under
# AddressSanitizer and UndefinedBehaviorSanitizer; a bounded fuzzing run of every harness;
# then the Python tests (pytest). Arguments go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh

for variant in release asan; do
  flags=(-DCMAKE_BUILD_TYPE=Release)
  [ "$variant" = asan ] && flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo -DBIXELS_SANITIZE=ON)
  cmake -S . -B "build/ctest-$variant" -G Ninja -DBIXELS_TESTS=ON "${flags[@]}" >/dev/null
  cmake --build "build/ctest-$variant"
  ctest --test-dir "build/ctest-$variant" --output-on-failure
done

bash scripts/fuzz.sh "${FUZZ_SECONDS:-60}"

.venv/bin/python -m pytest "$@"
