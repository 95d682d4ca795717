#!/usr/bin/env bash
# Sets up everything bixels needs on a Debian 12 or 13 machine: the system packages (with
# apt-get, as root or through sudo, only when one is missing), a virtual environment in
# .venv, and the bixels package with its test dependencies built into it.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ ninja-build pkg-config python3-dev python3-venv
          libopenexr-dev openexr libopenimageio-dev openimageio-tools libgtest-dev
          libsvgpp-dev libboost-dev libxml2-dev
          chromium)  # the viewer's tests run it headless
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then sudo=(); elif command -v sudo >/dev/null; then sudo=(sudo); else
    echo "setup: run as root or install: ${missing[*]}" >&2; exit 1
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

python=${PYTHON:-python3}
if [ ! -x .venv/bin/python ]; then
  "$python" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q ".[test]"
echo "setup: bixels $(.venv/bin/python -c 'import bixels; print(bixels.__version__)') is ready in .venv"
