"""bixels.refine_boundaries and bixels.refine on exact area-sampled renders (8-bit): boundaries
given off by up to 0.3 sample come back to the true curves, the misfit never rises, and the
refined image is what make gives with the refined boundaries."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

import bixels
from bixels import scenes
from support.edge_scenes import SIZE, dense, errors, flat, half_plane, jpeg_80, render

ORANGE = (0.9, 0.4, 0.2)


def shifted(lines, dx: float, dy: float) -> list[np.ndarray]:
    return [np.asarray(a, float) + (dx, dy) for a in lines]


def scaled(lines, centre, factor: float) -> list[np.ndarray]:
    return [centre + (np.asarray(a, float) - centre) * factor for a in lines]


def disc(radius: float, cx: float = SIZE / 2 + 0.3, cy: float = SIZE / 2 - 0.2) -> scenes.Shape:
    return scenes.Shape((scenes.disk(cx, cy, radius),), flat(ORANGE))


def rotated_square(angle: float, half: float = 9.0) -> scenes.Shape:
    c = np.array([SIZE / 2 + 0.37, SIZE / 2 - 0.21])
    corners = [c + half * np.array([math.cos(angle + k * math.pi / 2), math.sin(angle + k * math.pi / 2)]) * math.sqrt(2)
               for k in range(4)]
    return scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.95, 0.9, 0.85)))


@pytest.mark.parametrize("seed", range(6))
def test_straight_edges_shifted_by_up_to_0_3_come_back_within_0_05(seed):
    rng = np.random.default_rng(seed)
    normal = rng.uniform(0, 2 * math.pi)
    pixels, truth = render([half_plane(normal, rng.uniform(-0.5, 0.5))])
    across = rng.choice([-0.3, 0.3])  # along the edge's normal (moves along it change nothing)
    given_lines = shifted(truth, across * math.cos(normal), across * math.sin(normal))
    before, _ = errors(given_lines, truth)
    refined, report = bixels.refine_boundaries(given_lines, pixels, return_report=True)
    d, missed = errors(refined, truth)
    assert before.mean() > 0.29  # the test is not vacuous
    assert d.mean() <= 0.03 and d.max() <= 0.05, (d.mean(), d.max())
    assert missed == 0
    assert report.error_after < report.error_before and report.largest_shift <= 0.5


@pytest.mark.parametrize("radius", [3.0, 4.0, 6.0, 10.0, 18.0])
@pytest.mark.parametrize("how", ["moved", "grown", "shrunk"])
def test_discs_given_off_by_0_3_come_back_to_the_circle(radius, how):
    centre = np.array([SIZE / 2 + 0.3, SIZE / 2 - 0.2])
    pixels, truth = render([disc(radius, *centre)])
    given_lines = {"moved": shifted(truth, 0.21, -0.21), "grown": scaled(truth, centre, (radius + 0.3) / radius),
                   "shrunk": scaled(truth, centre, (radius - 0.3) / radius)}[how]
    refined = bixels.refine_boundaries(given_lines, pixels)
    assert len(refined) == 1 and np.array_equal(refined[0][0], refined[0][-1])  # still one closed loop
    d, _ = errors(refined, truth)
    assert d.mean() <= 0.02 and d.max() <= 0.05, (d.mean(), d.max())


@pytest.mark.parametrize("angle", [0.0, 0.3, math.pi / 4, 1.1])
def test_rotated_squares_keep_their_corners(angle):
    pixels, truth = render([rotated_square(angle)])
    refined = bixels.refine_boundaries(shifted(truth, -0.25, 0.15), pixels)
    d, missed = errors(refined, truth)
    # Within 0.05 but at the corners, where the two-colour fit sees a third side.
    assert d.mean() <= 0.025 and np.percentile(d, 90) <= 0.05 and d.max() <= 0.15, (d.mean(), d.max())
    assert missed <= 0.02


@pytest.mark.parametrize("drawn", ["three arms", "a line and an arm"])
def test_a_t_junction_moves_with_its_arms(drawn):
    c = np.array([SIZE / 2 + 0.3, SIZE / 2 - 0.2])
    far = 4 * SIZE
    top = scenes.polygon((-far, -far), (far, -far), (far, c[1]), (-far, c[1]))
    bottom = scenes.polygon((c[0], c[1]), (far, c[1]), (far, far), (c[0], far))
    pixels, truth = render([scenes.Shape((top,), flat((0.9, 0.3, 0.3))), scenes.Shape((bottom,), flat((0.3, 0.8, 0.3)))])
    left, right, down = np.array([[-1.0, c[1]], c]), np.array([c, [SIZE, c[1]]]), np.array([c, [c[0], SIZE]])
    given_lines = [left, right, down] if drawn == "three arms" else [np.vstack([left, right[1:]]), down]
    off = shifted(given_lines, 0.2, -0.25)
    refined = bixels.refine_boundaries(off, pixels)
    d, missed = errors(refined, truth)
    assert errors(off, truth)[0].mean() > 0.1
    assert d.mean() <= 0.05 and missed <= 0.02, (d.mean(), missed)
    # The arms still meet, at one point back near the true junction.
    ends = [tuple(p) for a in refined for p in (a[0], a[-1])]
    inner = {e for e in ends if min(e) > 0 and max(e) < SIZE - 1}
    assert len(inner) == 1 and ends.count(next(iter(inner))) == 3
    assert np.hypot(*(np.array(next(iter(inner))) - c)) <= 0.1


def test_a_loop_touched_by_a_line_keeps_the_junction():
    """A disc whose outline one line ends on (as boundaries(img) gives it: a loop from the
    junction back to itself): the loop opens there, and the junction stays shared."""
    centre = np.array([SIZE / 2 + 0.3, SIZE / 2 - 0.2])
    pixels, truth = render([disc(8.0, *centre)])
    loop = scenes.disk(*centre, 8.0)
    k = int(np.argmin(loop[:-1, 0]))  # the loop's leftmost point, where the line ends
    loop = np.vstack([loop[k:-1], loop[:k + 1]])
    line = np.array([[-1.0, loop[0][1]], loop[0]])
    refined = bixels.refine_boundaries(shifted([loop, line], 0.25, 0.1), pixels)
    d, _ = errors([a for a in refined if a[:, 0].min() > centre[0] - 9], truth)  # the disc's pieces
    assert d.mean() <= 0.05
    ends = [tuple(p) for a in refined for p in (a[0], a[-1])]
    junction = [e for e in set(ends) if ends.count(e) == 3]
    assert len(junction) == 1 and all(not np.array_equal(a[0], a[-1]) for a in refined)


def test_points_far_off_the_image_are_left_alone():
    pixels, truth = render([disc(8.0)])
    far = [np.array([[5.0, 5.0], [5e9, 5.0]]), np.array([[-1e11, -3e11], [2e11, 1e11]])]
    refined = bixels.refine_boundaries(far + truth, pixels)
    assert all(np.isfinite(a).all() for a in refined)
    assert [5e9, 5.0] in refined[0].tolist() and [-1e11, -3e11] in refined[1].tolist()


def test_noisy_pixels_still_pull_the_edge_back():
    pixels, truth = render([disc(9.0)], noise=0.02, seed=3)
    off = shifted(truth, 0.3, 0.0)
    refined = bixels.refine_boundaries(off, pixels)
    assert errors(refined, truth)[0].mean() < 0.5 * errors(off, truth)[0].mean()


@pytest.mark.parametrize("seed", range(3))
def test_detected_corners_and_junctions_stay_where_they_are(seed):
    """Where two flat colours do not explain the pixels even at the best move (a corner the
    local chain rounds, a junction's third colour), no point moves: refining clean
    detected boundaries moved corners up to 0.3 px off."""
    rng = np.random.default_rng(seed)
    c = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
    far = 4 * SIZE
    top = scenes.polygon(tuple(c), (c[0] + far, c[1]), (c[0] + far, c[1] - far), (c[0], c[1] - far))
    shapes = [rotated_square(rng.uniform(0, math.pi / 2), half=6.0), scenes.Shape((top,), flat((0.9, 0.3, 0.3)))]
    pixels, truth = render(shapes)
    lines = bixels.detect_boundaries(pixels)
    refined, report = bixels.refine_boundaries(lines, pixels, return_report=True)
    before, after = errors(lines, truth)[0], errors(refined, truth)[0]
    assert report.largest_shift <= 0.1 and after.max() <= before.max() + 0.05, (report.largest_shift, before.max(), after.max())


def test_edges_detected_in_jpeg_are_not_moved_farther_off():
    """Compression's errors are alike in neighbouring pixels, so a fit follows them: a move
    must lower the misfit by more than they could alone."""
    rng = np.random.default_rng(2)
    shapes = [half_plane(rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5)) for _ in range(4)]
    shapes += [disc(r) for r in (5.0, 9.0, 14.0)] + [rotated_square(rng.uniform(0, math.pi / 2))]
    before, after = [], []
    for shape in shapes:
        pixels, truth = render([shape])
        pixels = jpeg_80(pixels)
        lines = bixels.detect_boundaries(pixels)
        before.append(errors(lines, truth)[0])
        after.append(errors(bixels.refine_boundaries(lines, pixels), truth)[0])
    b, a = np.concatenate(before).mean(), np.concatenate(after).mean()
    assert a <= 1.05 * b, (b, a)


def test_refining_detected_small_print_moves_it_no_farther_off():
    """In small print a point's chain often has only mixtures on its stroke's side (the
    stroke's far side, or the next letter's, leaves its pixels out): moving the boundary and
    that side's colour together explains them alike, so the fit cannot place it, and
    following it moved the text scene's detected edges off (0.045 -> 0.056 px on average).
    Now it moves the mid-sized print nearer (0.041 -> 0.038) and the smallest a little
    farther (0.087 -> 0.092): on the whole, within 2%."""
    scene = scenes.scene("text")
    pixels = (np.round(np.clip(scenes.render_truth(scene), 0, 1) * 255) / 255).astype(np.float32)
    truth = cKDTree(dense(scenes.boundaries(scene)))
    lines = bixels.detect_boundaries(pixels)
    refined = bixels.refine_boundaries(lines, pixels)
    before, after = truth.query(dense(lines))[0].mean(), truth.query(dense(refined))[0].mean()
    assert after <= 1.02 * before, (before, after)


def test_refining_detected_bixels_keeps_their_curves():
    """Refining bixels refits the boundaries read from their codes, a polygon through tile
    points. Returned as that polygon, the demo's letters enlarged less sharply than before
    refinement (23.69 against 23.80 dB at 8x); in clean pixels the refined points come back as
    the curve through them, as detection's do (23.91)."""
    from bixels import quality

    scene = scenes.scene("demo")
    pixels = (np.round(np.clip(scenes.render_truth(scene), 0, 1) * 255) / 255).astype(np.float32)
    truth = scenes.render_truth(scene, scale=8)
    band = quality.edge_band(scenes.boundaries(scene), truth.shape[:2], 8)
    detected = bixels.make(pixels, boundaries="detect")
    refined = bixels.refine(detected, pixels)
    before, after = (quality.psnr(bixels.render(img, 8), truth, band) for img in (detected, refined))
    assert after >= before, (before, after)


@settings(max_examples=25, deadline=None)
@given(st.floats(0, 2 * math.pi), st.floats(-0.5, 0.5), st.floats(2.0, 14.0), st.floats(-0.45, 0.45),
       st.floats(-0.45, 0.45), st.sampled_from([0.0, 0.01, 0.05]), st.integers(0, 2**16))
def test_refinement_never_raises_the_misfit(angle, offset, radius, dx, dy, noise, seed):
    pixels, truth = render([half_plane(angle, offset), disc(radius)], noise=noise, seed=seed)
    refined, report = bixels.refine_boundaries(shifted(truth, dx, dy), pixels, return_report=True)
    assert report.error_after <= report.error_before
    assert report.largest_shift <= bixels._core.DEFAULTS["refine"]["max_shift"] + 1e-9
    assert all(np.isfinite(a).all() for a in refined)


def test_refine_makes_the_image_again_with_the_refined_boundaries():
    pixels, truth = render([disc(9.0)])
    off = shifted(truth, 0.25, 0.1)
    img = bixels.make(pixels, boundaries=off, point_bits=6)
    out, report = bixels.refine(img, pixels, return_report=True)
    assert out.point_bits == 6 and out.model == img.model
    # The same as refining the image's own boundary graph and making it again by hand.
    by_hand = bixels.make(pixels, boundaries=bixels.rasterize(bixels.refine_boundaries(bixels.boundaries(img), pixels),
                                                              SIZE, SIZE, point_bits=6))
    np.testing.assert_array_equal(out.codes, by_hand.codes)
    assert np.abs(bixels.render(out) - pixels).max() < 2e-3  # make reproduces the pixels
    assert report.make is not None and report.make.raster is not None
    d_before, _ = errors(bixels.boundaries(img), truth)
    d_after, _ = errors(bixels.boundaries(out), truth)
    assert d_after.mean() <= 0.05 < d_before.mean()


def test_refinement_make_cannot_solve_is_not_kept(tmp_path):
    """The half-level contours of small print leave slivers of regions, and refined, they
    leave make's system near singular: its samples reached 4e6 and showed the pixels worse
    than before. Refinement never shows them worse: the image comes back as it was, and the
    command line says so."""
    from skimage.measure import find_contours

    pixels = (np.round(np.clip(scenes.render_truth(scenes.scene("text")), 0, 1) * 255) / 255).astype(np.float32)
    grey = pixels.mean(-1)
    contours = [c[:, ::-1] for c in find_contours(grey, 0.5 * (grey.min() + grey.max()))]
    img = bixels.make(pixels, boundaries=contours)
    out, report = bixels.refine(img, pixels, return_report=True)
    assert not report.kept and not report.make.converged
    np.testing.assert_array_equal(out.samples, img.samples)
    np.testing.assert_array_equal(out.codes, img.codes)
    bixels.write_pixels(tmp_path / "in.png", pixels)
    bixels.boundaries_to_svg(contours, tmp_path / "contours.svg", 128, 128)
    run = run_cli("make", "in.png", "-b", "contours.svg", "--refine", "-o", "out.bxl", cwd=tmp_path)
    assert run.returncode == 0 and "refinement not kept" in run.stderr, run.stderr
    shown = bixels.render(bixels.read(tmp_path / "out.bxl"))
    assert np.abs(shown - pixels).max() <= np.abs(bixels.render(img) - pixels).max() + 1e-3  # half floats


@pytest.mark.parametrize("call, message", [
    (lambda p: bixels.refine_boundaries([np.array([[1.0, 1.0], [5.0, np.nan]])], p), "finite"),
    (lambda p: bixels.refine_boundaries([], p, max_shift=0), "max_shift"),
    (lambda p: bixels.refine_boundaries([], p, iterations=0), "iterations"),
    (lambda p: bixels.refine_boundaries([], np.full((4, 4, 3), np.nan, np.float32)), "column 0, row 0"),
    (lambda p: bixels.refine(bixels.make(p), p[:20]), "refine needs the pixels the image was made from"),
    (lambda p: bixels.refine_boundaries([], p[..., None, :]), "shape"),
])
def test_bad_input_is_a_clear_error(call, message):
    pixels, _ = render([disc(5.0)])
    with pytest.raises(bixels.BixelsError, match=message):
        call(pixels)


def run_cli(*args, cwd):
    return subprocess.run([sys.executable, "-m", "bixels", *map(str, args)], cwd=cwd, capture_output=True, text=True)


def test_make_refine_on_the_command_line(tmp_path):
    pixels, truth = render([disc(9.0)])
    bixels.write_pixels(tmp_path / "in.png", pixels)
    bixels.boundaries_to_svg(shifted(truth, 0.3, 0.0), tmp_path / "off.svg", SIZE, SIZE)
    plain = run_cli("make", "in.png", "-b", "off.svg", "-o", "plain.bxl", cwd=tmp_path)
    refined = run_cli("make", "in.png", "-b", "off.svg", "--refine", "-o", "refined.bxl", cwd=tmp_path)
    assert plain.returncode == 0 and refined.returncode == 0, refined.stderr
    assert "misfit" in refined.stdout + refined.stderr
    d_plain, _ = errors(bixels.boundaries(bixels.read(tmp_path / "plain.bxl")), truth)
    d_refined, _ = errors(bixels.boundaries(bixels.read(tmp_path / "refined.bxl")), truth)
    assert d_refined.mean() <= 0.05 < d_plain.mean()
    # Detected boundaries are refined too.
    detected = run_cli("make", "in.png", "--refine", "-o", "detected.bxl", cwd=tmp_path)
    assert detected.returncode == 0, detected.stderr
    for args in (["--refine", "--no-detect"], ["--refine-max-shift", "0.2"], ["--refine", "--refine-max-shift", "5"]):
        bad = run_cli("make", "in.png", *args, "-o", "none.bxl", cwd=tmp_path)
        assert bad.returncode != 0 and "refine" in bad.stderr and not (tmp_path / "none.bxl").exists(), args
        assert "Traceback" not in bad.stderr
