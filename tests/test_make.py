"""bixels.make (spec section 7): samples whose display at scale 1 reproduces the pixels."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import bixels
from support import display_model
from support.strategies import bixel_arrays

methods = ["gmres", "cg", "paper"]


def disk_scene(size=48, channels=3, seed=0):
    """Pixels of two smooth gradients split by circles, and the circles as polylines."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:size, 0:size].astype(np.float64)
    inside = np.zeros((size, size), bool)
    lines = []
    for cx, cy, r in rng.uniform([8, 8, 4], [size - 8, size - 8, 10], (3, 3)):
        inside |= np.hypot(x - cx, y - cy) < r
        t = np.linspace(0, 2 * np.pi, 97)
        lines.append(np.column_stack([cx + r * np.cos(t), cy + r * np.sin(t)]))
    ramp = np.stack([x / size, y / size, (x + y) / (2 * size)][:channels], axis=-1)
    pixels = np.where(inside[..., None], 0.9 - 0.3 * ramp, 0.1 + 0.4 * ramp).astype(np.float32)
    return pixels, lines


def value_range(p):
    return float(p.max() - p.min()) or 1.0


def test_without_boundaries_the_paper_model_returns_the_pixels():
    p = np.random.default_rng(1).uniform(0, 1, (9, 13, 3)).astype(np.float32)
    img, report = bixels.make(p, np.full((9, 13), 0xC0, np.uint8), model="paper", return_report=True)
    np.testing.assert_array_equal(img.samples, p)
    assert img.model == "paper"
    assert report.unknowns == 0 and report.operator_applications == 0 and report.converged


def test_without_boundaries_the_area_model_solves_every_sample():
    p = np.random.default_rng(1).uniform(0, 1, (9, 13, 3)).astype(np.float32)
    img, report = bixels.make(p, return_report=True)  # no boundaries given: none
    assert img.model == "area" and not img.has_boundaries()
    assert report.unknowns == 9 * 13 and report.converged
    assert np.abs(bixels.render(img) - p).max() <= 1e-5
    assert np.abs(img.samples - p).max() > 0.05  # deconvolved, not the pixels


@settings(max_examples=40)
@given(bixel_arrays(min_size=3, max_size=10), st.sampled_from(methods), st.sampled_from(["tent", "box"]))
def test_display_of_made_bixels_reproduces_the_pixels(arrays, method, filt):
    pixels, codes = arrays
    img, report = bixels.make(pixels, codes, method=method, filter=filt, return_report=True)
    shown = bixels.render(img, 1.0, filter=filt)
    if report.unseen_samples:  # a singular display: see test_display_area.py
        assert np.isfinite(img.samples).all() and report.converged == (report.final_residual <= 1e-6)
        return
    assert np.abs(shown - pixels).max() <= 1e-4 * value_range(pixels)
    assert report.converged and report.residuals[-1] <= 1e-6
    float_floor = 2e-7 * float(np.abs(img.samples).max()) / value_range(pixels)
    assert report.final_residual <= 1e-6 + float_floor
    np.testing.assert_array_equal(img.codes, codes)


@pytest.mark.parametrize("filt", ["tent", "box"])
def test_made_from_rasterised_circles_reproduces_and_sharpens(filt):
    pixels, lines = disk_scene()
    img, report = bixels.make(pixels, boundaries=lines, filter=filt, tol=1e-6, return_report=True)
    assert report.unknowns > 0 and report.converged
    assert np.abs(bixels.render(img, 1.0, filter=filt) - pixels).max() <= 1e-4 * value_range(pixels)
    # Under the paper's model the samples differ from the pixels only where the display
    # reads a boundary.
    paper, report = bixels.make(pixels, boundaries=lines, filter=filt, model="paper", return_report=True)
    assert 0 < np.count_nonzero(np.any(paper.samples != pixels, axis=2)) <= report.unknowns < pixels.size // 3


def test_solvers_agree():
    pixels, lines = disk_scene(seed=3)
    raster = bixels.rasterize(lines, 48, 48)
    made = {m: bixels.make(pixels, boundaries=raster, method=m, tol=1e-7) for m in methods}
    for m in methods[1:]:
        np.testing.assert_allclose(made[m].samples, made["gmres"].samples, atol=2e-5 * value_range(pixels))


def test_codes_boundaries_and_labels_give_the_same_bixels():
    pixels, _ = disk_scene(size=24, channels=1)
    labels = (pixels[:, :, 0] > 0.5).astype(np.int32)
    via_labels = bixels.make(pixels, labels=labels)
    r = bixels.codes_from_labels(labels)
    np.testing.assert_array_equal(bixels.make(pixels, r.codes, point_bits=r.point_bits).samples, via_labels.samples)
    np.testing.assert_array_equal(via_labels.codes, r.codes)


@settings(max_examples=30)
@given(bixel_arrays(min_size=3, max_size=8))
def test_area_model_recovers_the_bixels_that_formed_the_pixels(arrays):
    # The box average of the bixel function at scale 1 from 4 x 4 points per pixel: exact
    # for the bilinear part (no slice straddles a sample line), as the spec's area display.
    truth = bixels.BixelImage(*arrays)
    pixels = display_model.area_average(truth, 4, "box").astype(np.float32)
    made = bixels.make(pixels, truth.codes, model="area", filter="box", tol=1e-7, max_iter=500)
    np.testing.assert_allclose(display_model.area_average(made, 4, "box"), pixels, atol=2e-5)
    # The paper's model solves another equation: its samples need not form these pixels.
    paper = bixels.make(pixels, truth.codes, filter="box", model="paper")
    np.testing.assert_allclose(bixels.render(paper, 1.0, filter="box"), pixels, atol=1e-4)


def test_area_model_undoes_the_filtering_of_boundary_free_pixels():
    rng = np.random.default_rng(4)
    truth = bixels.BixelImage(rng.uniform(0, 1, (7, 9, 2)).astype(np.float32))
    pixels = display_model.area_average(truth, 4, "box").astype(np.float32)
    made = bixels.make(pixels, truth.codes, model="area", filter="box", tol=1e-7)
    np.testing.assert_allclose(made.samples, truth.samples, atol=1e-4)
    np.testing.assert_array_equal(bixels.make(pixels, truth.codes, model="paper").samples, pixels)


def test_report_records_the_solve():
    pixels, lines = disk_scene(seed=5)
    seen = []
    img, report = bixels.make(pixels, boundaries=lines, method="paper", tol=1e-5,
                              progress=lambda it, res: seen.append((it, res)), return_report=True)
    assert report.method == "paper" and report.iterations == len(seen) >= 2
    assert [it for it, _ in seen] == list(range(1, report.iterations + 1))
    assert report.residuals[1:] == [res for _, res in seen]
    assert report.residuals[0] > 1e-3 and report.residuals[-1] <= 1e-5
    assert report.operator_applications == report.iterations + 1  # one per step, one at S = P
    assert report.seconds > 0 and report.final_residual <= 2e-5
    assert "paper" in repr(report)
    d = report.as_dict()
    assert d["iterations"] == report.iterations and d["residuals"] == report.residuals
    assert (d["method"], d["converged"], d["unseen_samples"]) == ("paper", report.converged, 0)
    _, cg = bixels.make(pixels, boundaries=lines, method="cg", tol=1e-5, return_report=True)
    assert cg.operator_applications == 2 * cg.iterations + 1  # A and A^T per step, A^T not after the last


def test_residuals_of_the_paper_iteration_shrink_geometrically():
    pixels, lines = disk_scene(seed=6)
    _, report = bixels.make(pixels, boundaries=lines, method="paper", step=0.5, tol=1e-6, return_report=True)
    r = np.array(report.residuals)
    assert np.all(r[1:] < r[:-1])


def test_too_few_iterations_are_reported_not_hidden():
    pixels, lines = disk_scene(seed=7)
    img, report = bixels.make(pixels, boundaries=lines, method="paper", step=0.1, max_iter=3,
                              return_report=True)
    assert report.iterations == 3 and not report.converged and report.final_residual > 1e-6


def test_progress_errors_propagate():
    pixels, lines = disk_scene(seed=8)
    def stop(it, res):
        raise KeyError("stop here")
    with pytest.raises(KeyError, match="stop here"):
        bixels.make(pixels, boundaries=lines, progress=stop)


@pytest.mark.parametrize("kwargs, message", [
    ({"method": "lu"}, 'method must be "gmres", "cg" or "paper"'),
    ({"tol": 0.0}, "tolerance must be positive"),
    ({"tol": math.nan}, "tolerance must be positive"),
    ({"max_iter": 0}, "max_iter must be at least 1"),
    ({"step": 2.0}, r"step \(the paper's lambda\) must lie in \(0, 2\)"),
    ({"filter": "lanczos"}, 'filter must be "box" or "tent"'),
    ({"supersample": 0}, "supersample must lie in 1-64"),
    ({"progress": 3}, "progress must be callable"),
    ({"model": "gauss"}, 'model must be "area" or "paper"'),
])
def test_bad_arguments_raise_clear_errors(kwargs, message):
    codes = np.full((4, 5), 0xC0, np.uint8)
    codes[1, 1] = 0x80
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.make(np.zeros((4, 5), np.float32), codes, **kwargs)


def test_bad_inputs_raise_clear_errors():
    p = np.zeros((4, 5), np.float32)
    codes = np.full((4, 5), 0xC0, np.uint8)
    with pytest.raises(bixels.BixelsError, match="at most one of codes, boundaries, labels or mask, got codes, labels"):
        bixels.make(p, codes, labels=np.zeros((4, 5), int))
    with pytest.raises(bixels.BixelsError, match=r"labels must have shape \(H \* f, W \* f\)"):
        bixels.make(p, labels=np.zeros((5, 5), int))
    with pytest.raises(bixels.BixelsError, match="finite pixels"):
        bixels.make(np.full((4, 5), np.nan, np.float32), codes)
    with pytest.raises(bixels.BixelsError, match=r"pixels must have shape \(H, W\) or \(H, W, C\)"):
        bixels.make(np.zeros(5), codes)
    with pytest.raises(bixels.BixelsError, match="codes must have shape"):
        bixels.make(p, codes[:3])


def test_a_diverging_paper_iteration_returns_its_best_iterate():
    pixels, lines = disk_scene(seed=9)
    img, report = bixels.make(pixels, boundaries=lines, model="paper", method="paper", step=1.99,
                              max_iter=40, return_report=True)
    assert not report.converged
    assert report.final_residual <= min(report.residuals) * (1 + 1e-3) + 1e-6


@pytest.mark.parametrize("seed", range(3))
def test_a_region_the_display_hardly_sees_does_not_send_the_samples_off(seed):
    """Two boundaries a hair apart (as a detector can leave along a stroke) cut a sliver that
    few of the display's supersamples fall in: D is near singular, and GMRES, short of the
    pixels, chased the direction it hardly sees to samples of 1e15, garbage when enlarged.
    Its wildest sample is kept at its pixel value and the rest solved again: every other
    pixel is shown exactly, and the samples stay near the pixels' range."""
    one = np.array([(-0.5, 7.29), (1.49, 7.5), (1.62, 6.06), (-0.5, 5.91)])
    other = np.array([(7.44, 5.48), (6.5, 5.99), (5.46, 6.44), (4.5, 6.74), (3.5, 6.98), (2.5, 7.16),
                      (1.5, 7.27), (-0.49, 7.49), (-0.63, 6.13), (1.5, 5.92), (2.5, 5.82), (3.5, 5.58)])
    pixels = np.random.default_rng(seed).uniform(0, 1, (8, 8, 3)).astype(np.float32)
    img, report = bixels.make(pixels, boundaries=[one, other], return_report=True)
    assert np.abs(img.samples).max() < 10 and np.abs(bixels.render(img, 8)).max() < 10
    off = np.abs(bixels.render(img) - pixels).max(-1) > 1e-5
    assert not report.converged and 0 < off.sum() <= report.unseen_samples <= 3


def test_boundaries_labels_and_mask_are_rasterised_as_their_own_functions_do():
    rng = np.random.default_rng(5)
    pixels = rng.uniform(0, 1, (12, 14, 2))
    yy, xx = np.mgrid[0:24, 0:28]
    mask = ((xx - 13.3) ** 2 + (yy - 11.6) ** 2 < 60).astype(float)
    labels = (xx > 9).astype(np.int32) + 2 * (yy > 15)
    line = [np.array([[-1.0, 2.3], [15.0, 9.1]])]
    for boundaries_given, raster in ((dict(mask=mask), bixels.codes_from_mask(mask, 2)),
                          (dict(labels=labels), bixels.codes_from_labels(labels, 2)),
                          (dict(boundaries=line), bixels.rasterize(line, 14, 12))):
        img, report = bixels.make(pixels, **boundaries_given, return_report=True)
        np.testing.assert_array_equal(img.codes, raster.codes)
        assert report.raster.as_dict() == raster.report.as_dict()
        np.testing.assert_array_equal(img.samples, bixels.make(pixels, raster.codes,
                                                                  point_bits=raster.point_bits).samples)
    _, report = bixels.make(pixels, return_report=True)
    assert report.raster is None and report.as_dict()["raster"] is None


def test_a_map_of_the_wrong_size_is_refused_with_both_shapes():
    with pytest.raises(bixels.BixelsError, match=r"mask must have shape \(H \* f, W \* f\) for the pixels' "
                                                 r"\(12, 14\) and an integer f >= 1, got \(25, 28\)"):
        bixels.make(np.zeros((12, 14)), mask=np.zeros((25, 28)))


def test_make_takes_the_rasterisers_work_limits():
    line = [np.array([[-1.0, 2.3], [15.0, 9.1]])]
    with pytest.raises(bixels.BixelsError, match="max_crossings"):
        bixels.make(np.zeros((12, 14)), boundaries=line, max_crossings=3)
    assert bixels.make(np.zeros((12, 14)), boundaries=line, max_crossings=100).has_boundaries()


@pytest.mark.parametrize("method", methods)
def test_the_samples_do_not_depend_on_the_thread_count(method):
    """The solver's sums run over blocks fixed by the size, not by the threads (a large
    image: its vectors split over both threads)."""
    pixels, lines = disk_scene(size=320, seed=4)
    one, report = bixels.make(pixels, boundaries=lines, method=method, threads=1, return_report=True)
    two = bixels.make(pixels, boundaries=lines, method=method, threads=2)
    assert report.unknowns > 2 * 8192 * 4 and len(report.residuals) > 2
    np.testing.assert_array_equal(one.samples, two.samples)
