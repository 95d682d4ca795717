"""Careless use, round two: conversions that need memory that is not there, and threads
writing an image's numpy views while C++ reads the image. Each probe runs in a child
process under an address-space limit (prlimit --as) and a timeout, and must end in a clean
exception, not a signal."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

import bixels

ENV = {**os.environ, "OMP_NUM_THREADS": "1", "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}

needs_prlimit = pytest.mark.skipif(shutil.which("prlimit") is None, reason="needs prlimit (util-linux)")


def run_bounded(code: str, memory: int, timeout: float = 30) -> subprocess.CompletedProcess:
    """Runs Python code in a child under `prlimit --as=memory`; a hang fails the test."""
    try:
        return subprocess.run(["prlimit", f"--as={memory}", sys.executable, "-c", textwrap.dedent(code)],
                              capture_output=True, text=True, timeout=timeout, env=ENV)
    except subprocess.TimeoutExpired:
        pytest.fail(f"still running after {timeout} s:\n{code}")


# -- conversions needing more memory than there is ------------------------------------------

GiB4 = 4_000_000_000
OUT_OF_MEMORY = {
    "codes_from_mask": ("bixels.codes_from_mask(np.zeros((18000, 18000), np.float32))",
                        "codes_from_mask: not enough memory to convert mask (18000 x 18000 float32 to float64, 2.4 GiB)"),
    "codes_from_labels": ("bixels.codes_from_labels(np.zeros((18000, 18000), np.int32))",
                          "codes_from_labels: not enough memory to convert labels (18000 x 18000 int32 to int64"),
    "evaluate": ("bixels.BixelImage(np.zeros((4, 4, 3), np.float32)).evaluate(np.zeros((220_000_000, 2), np.float32))",
                 "evaluate: not enough memory to convert points (220000000 x 2 float32 to float64"),
    "rasterize": ("bixels.rasterize([np.zeros((220_000_000, 2), np.float32)], 16, 16)",
                  "rasterize: not enough memory to convert boundary polyline 0 (220000000 x 2 float32 to float64"),
    "BixelImage": ("bixels.BixelImage(np.zeros((19000, 19000), np.float64))",
                   "BixelImage: not enough memory to convert samples (19000 x 19000 float64 to float32"),
    "make": ("bixels.make(np.zeros((19000, 19000), np.float64))",
             "make: not enough memory to convert pixels (19000 x 19000 float64 to float32"),
    "codes_from_mask float64": ("bixels.codes_from_mask(np.zeros((17000, 17000), np.float64))",
                                "codes_from_mask: not enough memory to copy mask (17000 x 17000 float64, 2.2 GiB)"),
}


@needs_prlimit
@pytest.mark.parametrize("name", list(OUT_OF_MEMORY))
def test_a_conversion_without_memory_raises_memory_error_naming_it(name):
    call, message = OUT_OF_MEMORY[name]
    done = run_bounded(f"""
        import numpy as np, bixels
        try:
            {call}
            print("no error")
        except MemoryError as e:
            print("MemoryError:", e)
    """, GiB4)
    assert done.returncode == 0, f"signal or crash ({done.returncode}):\n{done.stderr[-2000:]}"
    assert done.stdout.startswith("MemoryError: " + message), done.stdout


@needs_prlimit
def test_a_cpp_allocation_failure_is_a_memory_error():
    # A grid whose estimate (22 + 8 C bytes a sample) passes the up-front check, but which the
    # address space the process already holds leaves no room for: the allocation fails in C++.
    done = run_bounded("""
        import numpy as np, bixels
        img = bixels.BixelImage(np.zeros((4, 4, 3), np.float32))
        try:
            bixels.resize(img, size=(4500, 4500))
            print("no error")
        except MemoryError as e:
            print("MemoryError:", e)
    """, 1 << 30)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("MemoryError: not enough memory"), done.stdout


# -- threads writing an image's views while C++ reads it -------------------------------------

RACE = """
    import sys, threading, time
    import numpy as np, bixels
    op = sys.argv[1]
    n = 96
    ys, xs = np.mgrid[0:2 * n, 0:2 * n]
    mask = (((xs - n) ** 2 + (ys - n) ** 2) < (0.6 * n) ** 2).astype(np.float32)
    good = bixels.codes_from_mask(mask, factor=2)
    img = bixels.BixelImage(np.random.default_rng(0).random((n, n, 3), dtype=np.float32), good.codes,
                            point_bits=good.point_bits)
    stop = False

    def writer():
        rng = np.random.default_rng(1)
        codes, samples = img.codes, img.samples  # views held for the whole run
        while not stop:
            codes[...] = rng.integers(0, 256, codes.shape, dtype=np.uint8)
            samples[...] = rng.random(samples.shape, dtype=np.float32) * 1e30
            samples[..., 0] = np.nan
            codes[...] = good

    affine = [[1.1, 0.1, 2.0], [-0.1, 1.0, 1.0]]
    calls = {
        "resize": lambda: bixels.resize(img, 1.3),
        "warp_bixels": lambda: bixels.warp_bixels(img, affine),
        "boundaries": lambda: bixels.boundaries(img),
        "boundary_stats": lambda: img.boundary_stats(),
        "render": lambda: bixels.render(img, 1.5),
        "warp": lambda: bixels.warp(img, affine),
        "evaluate": lambda: img.evaluate(np.random.default_rng(2).random((20000, 2)) * n),
        "patch_at": lambda: [img.patch_at(x + 0.3, 40.6) for x in range(n - 1)],
    }
    thread = threading.Thread(target=writer)
    thread.start()
    done, end = 0, time.monotonic() + 2.0
    try:
        while time.monotonic() < end or done < 3:
            calls[op]()
            done += 1
    finally:
        stop = True
        thread.join()
    print("calls", done)
"""


@pytest.mark.parametrize("op", ["resize", "warp_bixels", "boundaries", "boundary_stats", "render", "warp",
                                "evaluate", "patch_at"])
def test_writing_views_while_another_thread_reads_the_image_does_not_crash(op):
    try:
        done = subprocess.run([sys.executable, "-c", textwrap.dedent(RACE), op], capture_output=True, text=True,
                              timeout=60, env=ENV)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{op} with a writing thread still running after 60 s")
    assert done.returncode == 0, f"{op}: return code {done.returncode}\n{done.stderr[-2000:]}"
    assert done.stdout.startswith("calls"), done.stdout


def disk_image(n: int = 24) -> bixels.BixelImage:
    ys, xs = np.mgrid[0:n, 0:n]
    mask = (((xs - n / 2) ** 2 + (ys - n / 2) ** 2) < (n / 3) ** 2).astype(np.float32)
    r = bixels.codes_from_mask(mask)
    return bixels.BixelImage(np.random.default_rng(0).random((n, n, 3), dtype=np.float32), r.codes,
                             point_bits=r.point_bits)


def test_results_are_the_same_with_views_held():
    img = disk_image()
    expected = (bixels.render(img, 1.5), bixels.resize(img, 1.3), bixels.boundaries(img), img.boundary_stats())
    codes, samples = img.codes, img.samples  # the operations now read copies
    got = (bixels.render(img, 1.5), bixels.resize(img, 1.3), bixels.boundaries(img), img.boundary_stats())
    np.testing.assert_array_equal(got[0], expected[0])
    np.testing.assert_array_equal(got[1].codes, expected[1].codes)
    np.testing.assert_array_equal(got[1].samples, expected[1].samples)
    assert len(got[2]) == len(expected[2]) and all(np.array_equal(a, b) for a, b in zip(got[2], expected[2]))
    assert got[3] == expected[3]
    codes[0, 0] ^= 0x07  # still views of the image
    assert img.codes[0, 0] == codes[0, 0]
    samples[0, 0, 0] = 5
    assert img.samples[0, 0, 0] == 5


def test_views_taken_while_the_image_is_being_read_are_read_only_and_setters_refuse():
    img = disk_image()
    seen = []

    def sink(y0, strip):
        view = img.codes  # taken while render_strips reads the image itself
        seen.append(view.flags.writeable)
        with pytest.raises(ValueError, match="read-only"):
            view[0, 0] = 1
        with pytest.raises(bixels.BixelsError, match="model: the image is being read by render_strips"):
            img.model = "paper"
        with pytest.raises(bixels.BixelsError, match="being read by render_strips"):
            img.channel_names = ["a", "b", "c"]
        with pytest.raises(bixels.BixelsError, match="being read by render_strips"):
            img.canonicalize_codes()

    bixels.render_strips(img, sink, strip_rows=8)
    assert seen and not any(seen)
    img.model = "paper"  # once it returned
    assert img.codes.flags.writeable
