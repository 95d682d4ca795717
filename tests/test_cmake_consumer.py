"""cmake --install gives a CMake package: a separate project finds it with
find_package(Bixels CONFIG REQUIRED), links Bixels::bixels and computes what Python does."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import bixels

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")


def run(*cmd, **kw):
    done = subprocess.run(cmd, capture_output=True, text=True, **kw)
    assert done.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def test_installed_package_builds_a_consumer(tmp_path):
    build, prefix, consumer = tmp_path / "build", tmp_path / "prefix", tmp_path / "consumer"
    jobs = str(os.cpu_count() or 2)
    run("cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DBIXELS_TESTS=OFF",
        f"-DCMAKE_INSTALL_PREFIX={prefix}")
    run("cmake", "--build", build, "-j", jobs)
    run("cmake", "--install", build)
    assert (prefix / "include" / "bixels" / "evaluate.hpp").is_file()
    run("cmake", "-S", ROOT / "tests" / "consumer", "-B", consumer, f"-DCMAKE_PREFIX_PATH={prefix}")
    run("cmake", "--build", consumer)

    points = np.array([[0.5, 0.5], [1.4, 1.2], [1.6, 0.6], [2.0, 2.0], [0.2, 1.9]])
    out = run(consumer / "consumer", *[repr(float(v)) for v in points.ravel()])
    samples = (np.arange(9, dtype=np.float32) ** 2).reshape(3, 3)
    codes = np.full((3, 3), 0xC0, np.uint8)
    codes[1, 1] = 0x80 | (2 << 3) | 5
    want = bixels.BixelImage(samples, codes).evaluate(points)[:, 0]
    np.testing.assert_allclose([float(v) for v in out.split()], want, rtol=1e-6)
