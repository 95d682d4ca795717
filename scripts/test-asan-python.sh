#!/usr/bin/env bash
# The Python test suite against a build with AddressSanitizer and UndefinedBehaviorSanitizer
# (the module, the library and the OpenImageIO plugin), by hand: too slow for CI. Python
# itself is not instrumented, so the ASan runtime is preloaded, with libstdc++ (without it
# ASan's __cxa_throw interceptor finds no real __cxa_throw and aborts at the first C++
# exception); leak checking is off (the interpreter never frees much of what it allocates);
# pytest captures at the Python level only, so that a sanitizer report, written to file
# descriptor 2 just before the process ends, is not lost in pytest's capture file.
# Arguments go to pytest, for example: bash scripts/test-asan-python.sh tests/test_render.py
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BIXELS_ASAN_BUILD:-build-asanpy}
python=${PYTHON:-$( [ -x .venv/bin/python ] && echo "$PWD/.venv/bin/python" || command -v python3 )}

cmake -S . -B "$build" -G Ninja -DBIXELS_SANITIZE=ON -DBIXELS_PYTHON=ON -DBIXELS_TESTS=ON \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPython_EXECUTABLE="$python" >/dev/null
cmake --build "$build"

export LD_PRELOAD="$(gcc -print-file-name=libasan.so) $(gcc -print-file-name=libstdc++.so)"
export ASAN_OPTIONS=detect_leaks=0
export UBSAN_OPTIONS=print_stacktrace=1
# test_absurd_dimensions_... reads under a 1 GiB address-space limit, which ASan's shadow
# memory cannot start in.
PYTHONPATH="$build/python" "$python" -m pytest -x -q -p no:cacheprovider --capture=sys \
  --deselect tests/test_io.py::test_absurd_dimensions_are_refused_before_allocating "$@"
