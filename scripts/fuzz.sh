#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz with clang, AddressSanitizer and
# UndefinedBehaviorSanitizer, and runs each for a bounded time (default 60 s; by hand:
# `bash scripts/fuzz.sh 3600`). The SVG reader's two harnesses - libFuzzer on the C++ reader,
# atheris on the same through Python - share one such time, half each. Prints the executions each ran; an input that crashes a
# harness is saved under tests/fuzz/regressions/<harness>/ (replayed by the tests from then
# on) and makes this script fail; under CI it is printed instead (see keep_crashes).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
seconds=${1:-${FUZZ_SECONDS:-60}}

need=()
for p in clang libclang-rt-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo=(); [ "$(id -u)" -eq 0 ] || sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${need[@]}" >/dev/null
fi

build=build/fuzz
CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DBIXELS_FUZZ=ON -DBIXELS_PYTHON=OFF -DBIXELS_TESTS=OFF -DBIXELS_OIIO_PLUGIN=OFF >/dev/null
cmake --build "$build"

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/exr_read" "$work/evaluate_render" "$work/rasterize" "$work/detect" "$work/refine" "$work/svg"
# The SVG harnesses start from the seed drawing and every SVG that once broke the reader.
cp tests/fuzz/seeds/svg/*.svg tests/fuzz/regressions/svg/*.svg "$work/svg/"
# The EXR reader starts from valid files: every compression, HALF and FLOAT, with codes of
# every point-bit count.
.venv/bin/python - "$work/exr_read" <<'PY'
import sys
import numpy as np
import bixels
rng = np.random.default_rng(0)
bits = range(bixels.MIN_POINT_BITS, bixels.MAX_POINT_BITS + 1)
for k, compression in enumerate(bixels.COMPRESSIONS):
    h, w, c = 3 + k % 5, 2 + k % 7, 1 + k % 4
    p = bits[k % len(bits)]
    codes = rng.integers(0, 1 << (2 * p + 2), (h, w)).astype(bixels.code_dtype(p))
    img = bixels.BixelImage(rng.random((h, w, c), np.float32), codes, point_bits=p)
    bixels.write(f"{sys.argv[1]}/seed-{compression}.bxl", img, half=bool(k % 2), compression=compression)
PY
# Every harness also starts from each input that once broke it (a header bomb, a freed
# pointer in detection, ...), so this sanitized run replays them; CTest replays them unsanitized.
for corpus in exr_read evaluate_render rasterize detect refine; do
  find "tests/fuzz/regressions/$corpus" -type f ! -name README -exec cp {} "$work/$corpus/" \;
done

# A crashing input is kept as a regression input; under CI, whose checkout is thrown away,
# it is printed in base64 instead (to be added by hand) and does not fail the run.
keep_crashes() {  # harness, folder of crashing inputs, file suffix
  local f
  for f in "$2"/*; do
    [ -f "$f" ] || continue
    if [ "${CI:-}" = true ]; then
      echo "fuzz $1: crashing input (base64): $(base64 -w 0 "$f")"
    else
      cp "$f" "tests/fuzz/regressions/$1/$(basename "$f")$3"
      status=1
    fi
  done
}

status=0
svg_seconds=$(( (seconds + 1) / 2 ))
# harness, corpus folder, regressions folder, crash file suffix, seconds
for run in "exr_read exr_read exr_read - $seconds" "evaluate_render evaluate_render evaluate_render - $seconds" \
           "rasterize rasterize rasterize - $seconds" "detect detect detect - $seconds" \
           "refine refine refine - $seconds" \
           "svg_read svg svg .svg $svg_seconds"; do
  read -r name corpus regressions suffix time <<<"$run"
  if [ "$suffix" = - ]; then suffix=""; fi
  crashes="$work/crashes-$name/"
  mkdir -p "$crashes"
  log="$work/$name.log"
  TMPDIR="$work" "$build/tests/fuzz/fuzz_$name" -max_total_time="$time" -timeout=10 \
    -rss_limit_mb=2048 -artifact_prefix="$crashes" -print_final_stats=1 "$work/$corpus" >"$log" 2>&1 || true
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  # libFuzzer also saves inputs slower than its -report_slow_units (10 s): said, not kept.
  slow=$(find "$crashes" -type f -name 'slow-unit-*' | wc -l)
  find "$crashes" -type f -name 'slow-unit-*' -delete
  found=$(find "$crashes" -type f | wc -l)
  echo "fuzz $name: $runs executions in ${time} s, $found crashes, $slow slow inputs (10 s or more)"
  if [ "$found" -gt 0 ]; then
    grep -E "ERROR|SUMMARY" "$log" | head -5 || true
    keep_crashes "$regressions" "$crashes" "$suffix"
  fi
done
# The same reader through Python, to codes (bixels.rasterize): the bindings' side, with atheris.
mkdir -p "$work/crashes-svg"
if .venv/bin/python -m pip install -q atheris 2>/dev/null; then
  log="$work/svg.log"
  (cd "$work" && TMPDIR="$work" "$root/.venv/bin/python" "$root/tests/fuzz/fuzz_svg.py" \
      -max_total_time="$svg_seconds" -timeout=30 -artifact_prefix="$work/crashes-svg/" \
      -print_final_stats=1 "$work/svg" >"$log" 2>&1) || true
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  found=$(find "$work/crashes-svg" -type f | wc -l)
  echo "fuzz svg (python): $runs executions in ${svg_seconds} s, $found crashes"
  if [ "$found" -gt 0 ]; then
    grep -A3 "Uncaught" "$log" | head -8 || true
    keep_crashes svg "$work/crashes-svg" .svg
  fi
else
  echo "fuzz svg (python): atheris could not be installed for this Python; skipped"
fi
exit $status
