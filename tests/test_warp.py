"""bixels.warp to pixels: render generalised to any inverse map (warp.hpp)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support import display_model
from bixels import transforms
from support.strategies import bilinear, bixel_arrays
from test_render import vertical_boundary

IDENTITY = np.array([[1.0, 0, 0], [0, 1, 0]])
scales = st.sampled_from([1.0, 2.0, 8.0, 0.5, 0.37, 1.5, 2.7, 3.3])
filters = st.sampled_from(["tent", "box"])
REPO = Path(__file__).resolve().parents[1]


def warp_model(img, inverse, size, scale, q=4, filt="tent", background=None, model="paper"):
    """An independent reading of the warp, float64 (H', W', C): the spec's display
    (display_model) with every destination point inverse-mapped before it is evaluated by
    BixelImage.evaluate / evaluate_bilinear; with a background, the filtered share of
    supersamples outside [-0.5, W - 0.5] x [-0.5, H - 0.5] shows it instead. Under the
    model "area" the supersamples carry the whole bixel value and there is no base."""
    wo, ho = display_model.output_size(*size, scale)
    xs, wx = display_model.footprint(wo, scale, q, filt)
    ys, wy = display_model.footprint(ho, scale, q, filt)
    px, py = np.meshgrid(xs.ravel(), ys.ravel())
    sx, sy = inverse(px.ravel(), py.ravel())
    points = np.column_stack([sx, sy])
    residue = img.evaluate(points).astype(np.float64)
    if model == "paper":
        residue -= img.evaluate_bilinear(points)
    outside = ((sx < -0.5) | (sy < -0.5) | (sx > img.width - 0.5) | (sy > img.height - 0.5))
    if background is not None:
        residue[outside] = 0
    residue = residue.reshape(ho, ys.shape[1], wo, xs.shape[1], img.channels)
    filtered = np.einsum("vk,uw,vkuwc->vuc", wy, wx, residue)
    cx, cy = np.meshgrid(display_model.pixel_centres(wo, scale), display_model.pixel_centres(ho, scale))
    centres = np.column_stack(inverse(cx.ravel(), cy.ravel()))
    base = bilinear(img.samples, centres).reshape(ho, wo, img.channels) * (model == "paper")
    if background is None:
        return base + filtered
    share = np.einsum("vk,uw,vkuw->vu", wy, wx, outside.reshape(ho, ys.shape[1], wo, xs.shape[1]))[..., None]
    return base * (1 - share) + filtered + share * np.asarray(background, float)


def affine_inverse(m):
    """The inverse map of a (2, 3) source -> destination matrix, over arrays."""
    a = np.linalg.inv(np.vstack([m, [0, 0, 1]]))
    return lambda x, y: (a[0, 0] * x + a[0, 1] * y + a[0, 2], a[1, 0] * x + a[1, 1] * y + a[1, 2])


# ------------------------------------------------------------------ the identity is render

@settings(max_examples=60, deadline=None)
@given(bixel_arrays(), scales, filters, st.integers(1, 5), st.booleans())
def test_identity_warp_is_render_under_the_paper_model(arrays, scale, filt, q, antialias):
    img = bixels.BixelImage(*arrays, model="paper")
    expected = bixels.render(img, scale, supersample=q, filter=filt, antialias=antialias)
    for transform in (IDENTITY, lambda x, y: (x, y)):
        got = bixels.warp(img, transform, scale, supersample=q, filter=filt, antialias=antialias)
        assert got.dtype == np.float32 and got.shape == expected.shape
        np.testing.assert_allclose(got, expected, rtol=0, atol=2e-6)


def test_identity_warp_of_a_scene_is_render_bit_for_bit():
    img = vertical_boundary()
    img.model = "paper"
    for scale, filt in ((1.0, "tent"), (8.0, "tent"), (2.7, "box")):
        np.testing.assert_array_equal(bixels.warp(img, IDENTITY, scale, filter=filt),
                                      bixels.render(img, scale, filter=filt))


def test_non_finite_samples_stay_where_render_puts_them():
    img = vertical_boundary()
    img.model = "paper"
    img.samples[5, 3] = np.nan
    img.samples[12, 14] = np.inf
    for scale in (1.0, 3.0):
        np.testing.assert_array_equal(bixels.warp(img, IDENTITY, scale), bixels.render(img, scale))


def test_identity_with_a_background_is_render_inside():
    img = vertical_boundary()
    img.model = "paper"
    np.testing.assert_array_equal(bixels.warp(img, IDENTITY, 3.0, background=7.0, filter="box"),
                                  bixels.render(img, 3.0, filter="box"))
    # The tent reaches half an output pixel past the image's footprint: only the outermost
    # ring of pixels takes in some background.
    tent = bixels.warp(img, IDENTITY, 3.0, background=7.0, filter="tent")
    np.testing.assert_array_equal(tent[1:-1, 1:-1], bixels.render(img, 3.0, filter="tent")[1:-1, 1:-1])
    assert np.all(tent[0] > bixels.render(img, 3.0, filter="tent")[0])


# ------------------------------------------------------------------ sharpness under a warp

@pytest.mark.parametrize("filt", ["tent", "box"])
def test_rotated_edge_stays_sharp(filt):
    """The boundary x = 10.3125 turned by 30 degrees and shown at 8x: across the edge the
    output rises from 10% to 90% within 1.5 output pixels, where bilinear takes ~8."""
    img = vertical_boundary(height=32, width=32, column=15)
    edge_x, centre, scale = 15 + 2.5 / 8, (15.5, 15.5), 8.0
    turn = transforms.rotation(30.0, centre)
    for image, widest in ((img, 1.5), (bixels.BixelImage(img.samples), None)):
        out = bixels.warp(image, turn, scale, filter=filt)[..., 0].astype(np.float64)
        x, y = np.meshgrid(*((np.arange(n) + 0.5) / scale - 0.5 for n in out.shape[::-1]))
        sx, sy = affine_inverse(turn)(x, y)
        # Signed distance from the edge in output pixels, along the turned normal; away
        # from the image's sides and only where the flat colours meet.
        distance = (sx - edge_x) * scale
        inner = (sy > 4) & (sy < 27) & (np.abs(distance) < 6 * scale)
        between = inner & (out > 0.1) & (out < 0.9)
        width = distance[between].max() - distance[between].min()
        if widest is not None:
            assert width <= widest
            half = inner & (np.abs(out - 0.5) < 0.1)
            assert np.abs(distance[half]).max() < 0.6  # and in place
        else:
            assert width >= 5


# ------------------------------------------------------------------ transform forms agree

def test_affine_agrees_with_callable_and_displacement_field():
    rng = np.random.default_rng(3)
    samples = rng.uniform(0, 1, (24, 28, 3)).astype(np.float32)
    codes = rng.integers(0, 256, (24, 28)).astype(np.uint8)
    img = bixels.BixelImage(samples, codes)
    # Entries with many digits, so that no supersample maps exactly onto a tile side: there
    # the two sides' patches may differ, and the last bit of the two inverses decides.
    m = np.array([[0.91234, -0.35678, 4.21357], [0.30987, 1.10123, -2.70741]])
    scale = 2.0
    by_matrix = bixels.warp(img, m, scale)
    np.testing.assert_allclose(bixels.warp(img, affine_inverse(m), scale), by_matrix, atol=1e-5)
    field = transforms.displacement_field(affine_inverse(m), 28, 24)
    by_field = bixels.warp(img, field, scale)
    # A field is clamped at its sides, so it is the affine map only over its sample rectangle:
    # compare the pixels whose footprint lies inside.
    inner = (slice(4, -4), slice(4, -4))
    np.testing.assert_allclose(by_field[inner], by_matrix[inner], atol=1e-5)


def test_integer_translation_equals_rendering_the_shifted_image():
    rng = np.random.default_rng(5)
    samples = rng.uniform(-1, 1, (30, 34, 2)).astype(np.float32)
    codes = rng.integers(0, 256, (30, 34)).astype(np.uint8)
    img = bixels.BixelImage(samples, codes)
    ox, oy, w, h = 6, 4, 20, 18  # the crop's sample (x, y) is the image's (x + ox, y + oy)
    crop = bixels.BixelImage(samples[oy:oy + h, ox:ox + w].copy(), codes[oy:oy + h, ox:ox + w].copy())
    shift = np.array([[1.0, 0, -ox], [0, 1, -oy]])
    # Scales whose supersample positions are binary fractions, so that the shift is exact
    # in floating point (a point on a segment stays on it).
    for scale in (1.0, 2.0, 4.0):
        got = bixels.warp(img, shift, scale, size=(w, h))
        expected = bixels.render(crop, scale)
        # Tiles within two samples of the crop's sides lose neighbours their patches read.
        k = int(3 * scale) + 1
        np.testing.assert_allclose(got[k:-k, k:-k], expected[k:-k, k:-k], atol=2e-6)


# ------------------------------------------------------------------ against the numpy model

@st.composite
def small_images(draw):
    samples, codes = draw(bixel_arrays(min_size=3, max_size=8))
    return bixels.BixelImage(samples, codes)


@settings(max_examples=40, deadline=None)
@given(small_images(), st.sampled_from(["swirl", "perspective", "affine"]), scales, filters,
       st.integers(1, 4), st.sampled_from([None, 0.25]), st.sampled_from(["area", "paper"]))
def test_values_match_the_numpy_model(img, kind, scale, filt, q, background, model):
    w, h = img.width, img.height
    if kind == "swirl":
        inverse = transforms.swirl(((w - 1) / 2, (h - 1) / 2), 0.6 * max(w, h), 70.0)
    elif kind == "perspective":
        inverse = transforms.homography([[1.05, 0.1, 0.3], [-0.05, 0.95, 0.2], [0.02, 0.015, 1.0]])
    else:
        inverse = affine_inverse(np.array([[0.8, 0.45, 0.61], [-0.4, 0.9, 1.37]]))
    size = (w + 1, h)
    got = bixels.warp(img, inverse, scale, size=size, supersample=q, filter=filt, background=background,
                      model=model)
    expected = warp_model(img, inverse, size, scale, q, filt, background, model)
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-5)


def test_background_shows_outside_the_image_with_an_antialiased_edge():
    img = bixels.BixelImage(np.ones((8, 8, 3), np.float32))
    shift = np.array([[1.0, 0, 4.0], [0, 1, 0]])  # the image covers destination x in [3.5, 11.5]
    out = bixels.warp(img, shift, 4.0, size=(16, 8), background=(0.0, 0.5, 1.0), filter="tent")
    centres = (np.arange(out.shape[1]) + 0.5) / 4 - 0.5
    np.testing.assert_array_equal(out[:, centres < 3.0], np.broadcast_to([0, 0.5, 1], out[:, centres < 3.0].shape))
    # Inside, but for the top and bottom rows, whose tent reaches past the image's y extent.
    np.testing.assert_allclose(out[1:-1, (centres > 4.0) & (centres < 11.0)], 1.0)
    np.testing.assert_allclose(out[:, centres > 12.0], np.broadcast_to([0, 0.5, 1], out[:, centres > 12.0].shape))
    edge = out[4, (centres > 3.2) & (centres < 3.8), 0]  # footprints across x = 3.5
    assert np.all(np.diff(edge) > 0) and 0 < edge.min() and edge.max() < 1  # a ramp, not a jump
    # Point sampling shows the background where the centre falls outside.
    point = bixels.warp(img, shift, 4.0, size=(16, 8), background=0.0, antialias=False)
    np.testing.assert_array_equal(point[0, :, 0], (centres >= 3.5) & (centres <= 11.5))


# ------------------------------------------------------------------ sizes and threads

def test_output_sizes():
    img = bixels.BixelImage(np.zeros((10, 12), np.float32))
    assert bixels.warp(img, IDENTITY, 2.5).shape == (25, 30, 1)
    assert bixels.warp(img, lambda x, y: (x, y), 0.5).shape == (5, 6, 1)
    assert bixels.warp(img, np.zeros((7, 9, 2)), 2.0).shape == (14, 18, 1)  # the field's size
    assert bixels.warp(img, np.zeros((7, 9, 2)), 1.5, size=(5, 4)).shape == (6, 8, 1)
    assert bixels.warp(img, IDENTITY, size=(40, 3)).shape == (3, 40, 1)


def test_threads_and_batches_do_not_change_the_result():
    rng = np.random.default_rng(8)
    img = bixels.BixelImage(rng.uniform(0, 1, (40, 50, 3)).astype(np.float32),
                            rng.integers(0, 256, (40, 50)).astype(np.uint8))
    swirl = transforms.swirl((24.5, 19.5), 22.0, 90.0)
    field = transforms.displacement_field(swirl, 50, 40)
    for transform in (swirl, field):
        one = bixels.warp(img, transform, 3.0, threads=1)
        np.testing.assert_array_equal(bixels.warp(img, transform, 3.0, threads=2), one)
        np.testing.assert_array_equal(bixels.warp(img, transform, 3.0, threads=5), one)


def test_callable_is_called_in_large_batches_from_the_calling_thread():
    import threading
    img = bixels.BixelImage(np.zeros((30, 30, 1), np.float32))
    calls = []

    def inverse(x, y):
        calls.append((threading.get_ident(), x.size))
        return x, y

    bixels.warp(img, inverse, 4.0, threads=2)
    assert {ident for ident, _ in calls} == {threading.get_ident()}
    assert len(calls) <= 4 and sum(n for _, n in calls) >= 120 * 120 * 16


# ------------------------------------------------------------------ bad input

def bad(match, *args, **kwargs):
    img = kwargs.pop("img", bixels.BixelImage(np.zeros((6, 6, 3), np.float32)))
    with pytest.raises(bixels.BixelsError, match=match):
        bixels.warp(img, *args, **kwargs)


def test_bad_transforms_raise_clear_errors():
    bad("singular", np.array([[1.0, 2, 0], [2, 4, 0]]))
    bad("non-finite", np.array([[1.0, 0, np.inf], [0, 1, 0]]))
    bad("non-finite", np.array([[1.0, 0, np.nan], [0, 1, 0]]))
    bad("shape", np.eye(2))
    bad("shape", np.zeros((4, 4, 3)))
    bad("real numbers", np.array([["a", "b", "c"], ["d", "e", "f"]]))
    bad("non-finite", np.full((4, 4, 2), np.nan))
    bad("transform", "swirl")


def test_bad_callables_raise_clear_errors_or_their_own():
    bad("two arrays", lambda x, y: x)
    bad("two arrays", lambda x, y: (x, y, x))
    bad("coordinates for", lambda x, y: (x[:-1], y[:-1]))
    bad("real numbers", lambda x, y: (x.astype(str), y))
    bad("non-finite source point", lambda x, y: (x / 0 if False else np.where(x > 2, np.nan, x), y))
    bad("non-finite source point", lambda x, y: (x, np.full_like(y, np.inf)))

    class Refused(Exception):
        pass

    def raising(x, y):
        raise Refused("no")

    with pytest.raises(Refused, match="no"):
        bixels.warp(bixels.BixelImage(np.zeros((6, 6), np.float32)), raising, 2.0, threads=2)


def test_bad_options_raise_clear_errors():
    bad("scale", IDENTITY, -1.0)
    bad("scale", IDENTITY, float("nan"))
    bad("no output pixels", IDENTITY, 0.01)
    bad("size", IDENTITY, size=(0, 5))
    bad("size", IDENTITY, size=(2.5, 5))
    bad("size", IDENTITY, size=(5,))
    bad("size", IDENTITY, size="big")
    bad("size", IDENTITY, size=(1e12, 1e12))
    bad("too large", IDENTITY, size=(2**30, 2**30))
    bad("too large", IDENTITY, 1e8)
    bad(r"needs [0-9.]+ [TP]iB, more than the [0-9.]+ GiB of memory here", IDENTITY, 1e6)
    bad(r"warp output 6000000 x 6000000 x 3 needs 392.9 TiB, more than", IDENTITY, size=(6_000_000, 6_000_000))
    bad("supersample", IDENTITY, supersample=0)
    bad("filter", IDENTITY, filter="gauss")
    bad("background", IDENTITY, background=(1.0, 2.0))
    bad("background", IDENTITY, background=np.zeros((2, 3)))
    bad("finite", IDENTITY, background=np.nan)


def test_warp_bixels_is_the_warped_bixel_image():
    img = vertical_boundary()
    turn = transforms.rotation(20.0, (11.5, 11.5))
    out = bixels.warp_bixels(img, turn, size=(30, 26))
    assert isinstance(out, bixels.BixelImage) and (out.width, out.height) == (30, 26)
    assert out.has_boundaries() and out.model == img.model
    image, report = bixels.warp_bixels(img, turn, return_report=True)
    assert isinstance(image, bixels.BixelImage) and (image.width, image.height) == (img.width, img.height)
    assert report.raster.cut_edges > 0


# ------------------------------------------------------------------ the gallery

def edge_rises(panel: np.ndarray, reach: int = 6) -> np.ndarray:
    """10-90% rises, in pixels, of the strong edges met along the rows of a picture's
    luminance: at each steepest step of a row, the monotone run through it (at most `reach`
    pixels each way), when it changes by over 0.15; the count of its pixels strictly
    between 10% and 90% of that change."""
    rises = []
    for row in panel.mean(axis=2)[::3]:
        d = np.diff(row)
        steep = np.abs(d)
        peaks = np.flatnonzero((steep > 0.04) & (steep >= np.r_[0, steep[:-1]]) & (steep > np.r_[steep[1:], 0]))
        for p in peaks:
            a, b = p, p
            while a > max(p - reach, 0) and np.sign(d[a - 1]) == np.sign(d[p]):
                a -= 1
            while b < min(p + reach, len(d) - 1) and np.sign(d[b + 1]) == np.sign(d[p]):
                b += 1
            run = row[a:b + 2]
            if abs(run[-1] - run[0]) > 0.15:
                t = (run - run[0]) / (run[-1] - run[0])
                rises.append(np.count_nonzero((t > 0.1) & (t < 0.9)))
    return np.array(rises)


def test_gallery_writes_sharper_bixel_pictures(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(Path(bixels.__file__).parents[1])}
    done = subprocess.run([sys.executable, str(REPO / "examples" / "warp_gallery.py"), "--out", str(tmp_path)],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    side = 128 * 3  # the shapes scene at 3x; demo.labelled_row's 22-pixel labels, 6-pixel gap
    for name in ("swirl", "perspective"):
        path = tmp_path / f"warp-{name}.png"
        assert path.stat().st_size < 400_000
        picture = bixels.read_pixels(path)
        assert picture.shape == (side + 22, 2 * side + 6, 3)
        bixel_half, bicubic_half = picture[22:, :side], picture[22:, side + 6:]
        sharp, soft = edge_rises(bixel_half), edge_rises(bicubic_half)
        assert len(sharp) > 50 and len(soft) > 50
        assert np.median(sharp) < np.median(soft) and np.mean(sharp) < 0.9 * np.mean(soft), \
            (np.median(sharp), np.median(soft), np.mean(sharp), np.mean(soft))
