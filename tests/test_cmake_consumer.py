"""cmake --install gives a CMake package: a separate project finds it with
find_package(Bixels CONFIG REQUIRED), links Bixels::bixels and computes what Python does;
the README's C++ example builds and runs against it too."""

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import bixels
from support.readme_blocks import blocks

ROOT = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.skipif(shutil.which("cmake") is None, reason="cmake is not installed")


def run(*cmd, **kw):
    done = subprocess.run([str(c) for c in cmd], capture_output=True, text=True, **kw)
    assert done.returncode == 0, f"{' '.join(map(str, cmd))} failed:\n{done.stdout}\n{done.stderr}"
    return done.stdout


def readme_program() -> str:
    """The README's C++ block, its statements wrapped in main()."""
    cpp = next(b for b in blocks("cpp"))
    includes = [line for line in cpp.splitlines() if line.startswith("#include")]
    body = [line for line in cpp.splitlines() if not line.startswith("#include")]
    return "\n".join(includes + ["int main() {"] + body + ["    return 0;", "}"]) + "\n"


def test_installed_package_builds_a_consumer(tmp_path):
    build, prefix, consumer = tmp_path / "build", tmp_path / "prefix", tmp_path / "consumer"
    jobs = str(os.cpu_count() or 2)
    run("cmake", "-S", ROOT, "-B", build, "-DCMAKE_BUILD_TYPE=Release", "-DBIXELS_TESTS=OFF",
        f"-DCMAKE_INSTALL_PREFIX={prefix}")
    run("cmake", "--build", build, "-j", jobs)
    run("cmake", "--install", build)
    assert (prefix / "include" / "bixels" / "evaluate.hpp").is_file()
    # The consumer project, plus the README's C++ example made into a program.
    source = tmp_path / "consumer-source"
    shutil.copytree(ROOT / "tests" / "consumer", source)
    (source / "readme.cpp").write_text(readme_program())
    with open(source / "CMakeLists.txt", "a") as f:
        f.write("add_executable(readme_example readme.cpp)\n"
                "target_link_libraries(readme_example PRIVATE Bixels::bixels)\n")
    run("cmake", "-S", source, "-B", consumer, f"-DCMAKE_PREFIX_PATH={prefix}")
    run("cmake", "--build", consumer)
    rng = np.random.default_rng(1)
    bixels.write(tmp_path / "demo.bxl", bixels.BixelImage(
        rng.random((24, 32, 3), np.float32), rng.integers(0, 256, (24, 32)).astype(np.uint8)))
    run(consumer / "readme_example", cwd=tmp_path)

    points = np.array([[0.5, 0.5], [1.4, 1.2], [1.6, 0.6], [2.0, 2.0], [0.2, 1.9]])
    out = run(consumer / "consumer", *[repr(float(v)) for v in points.ravel()])
    samples = (np.arange(9, dtype=np.float32) ** 2).reshape(3, 3)
    codes = np.full((3, 3), 0xC0, np.uint8)
    codes[1, 1] = 0x80 | (2 << 3) | 5
    want = bixels.BixelImage(samples, codes).evaluate(points)[:, 0]
    np.testing.assert_allclose([float(v) for v in out.split()], want, rtol=1e-6)
