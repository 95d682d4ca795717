"""Every command in README.md runs, so the README cannot go stale. (The C++ example is
compiled and run by test_cmake_consumer.py; the set-up commands are what CI runs.)"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.readme_blocks import README, blocks, commands

ROOT = README.parent


@pytest.fixture
def shell_env(tmp_path: Path) -> dict:
    """PATH with a `bixels` command for the Python running these tests."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    shim = bin_dir / "bixels"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m bixels "$@"\n')
    shim.chmod(0o755)
    return {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}",
            "PYTHONPATH": str(Path(bixels.__file__).parents[1])}


def test_the_two_set_up_commands_are_what_ci_runs():
    setup, tests = commands(blocks("sh")[0])
    assert setup == "bash scripts/setup.sh && .venv/bin/bixels demo"
    assert tests == "bash scripts/test.sh"
    assert "bash scripts/test.sh" in (ROOT / ".ci" / "run").read_text()


def test_command_line_and_openimageio_examples_run(tmp_path: Path, shell_env: dict):
    lines = [c for block in blocks("sh")[1:] for c in commands(block)
             if "build/dev" not in c]  # the developer loop builds the tree: run by CI itself
    if shutil.which("oiiotool") is None:
        lines = [c for c in lines if "oiiotool" not in c and "iinfo" not in c]
    for line in lines:
        done = subprocess.run(line, shell=True, cwd=tmp_path, env=shell_env, capture_output=True,
                              text=True, timeout=600)
        assert done.returncode == 0, f"README command failed: {line}\n{done.stdout}\n{done.stderr}"
        if "iinfo" in line:
            assert "bixel" in done.stdout.split("\n")[0] or "format: bixel" in done.stdout.lower()
    assert bixels.read_pixels(tmp_path / "big.png").shape[:2] == (64 * 8, 96 * 8)
    demo = bixels.read(tmp_path / "demo" / "demo.bxl")
    np.testing.assert_array_equal(bixels.read(tmp_path / "copy.bxl").codes, demo.codes)
    assert bixels.read(tmp_path / "demo-2x.bxl").width == demo.width * 2
    if shutil.which("oiiotool") is not None:  # made by the plugin from the demo's SVG
        np.testing.assert_array_equal(bixels.read(tmp_path / "made.bxl").codes, demo.codes)


def test_python_example_runs(tmp_path: Path, monkeypatch):
    (code,) = blocks("python")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, str(README), "exec"), {})
    assert (tmp_path / "example.bxl").is_file()
