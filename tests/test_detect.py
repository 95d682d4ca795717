"""bixels.detect_boundaries on exact area-sampled renders (scenes.render_truth, 8-bit): how
far the detected boundaries lie from the true curves, what they miss, and that make takes
them."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial import cKDTree

import bixels
from bixels import scenes
from support.edge_scenes import SIZE, dense, errors, flat, half_plane, jpeg_80, render


@pytest.mark.parametrize("seed", range(8))
def test_straight_edges_at_random_angles_and_offsets(seed):
    rng = np.random.default_rng(seed)
    pixels, truth = render([half_plane(rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5))])
    found = bixels.detect_boundaries(pixels)
    d, missed = errors(found, truth)
    assert d.mean() <= 0.01 and d.max() <= 0.05
    assert missed <= 0.02


@pytest.mark.parametrize("radius", [2.5, 3.0, 5.0, 8.3, 15.0, 21.0])
def test_discs_are_one_closed_loop_on_the_circle(radius):
    """Discs too small for smooth pixels inside take their colour from their core pixel."""
    pixels, truth = render([scenes.Shape((scenes.disk(SIZE / 2 + 0.3, SIZE / 2 - 0.2, radius),),
                                         flat((0.9, 0.4, 0.2)))])
    found, report = bixels.detect_boundaries(pixels, return_report=True)
    assert len(found) == 1 and np.array_equal(found[0][0], found[0][-1])
    assert report["junctions"] == 0
    d, missed = errors(found, truth)
    assert d.mean() <= (0.035 if radius < 4 else 0.015) and np.percentile(d, 99) <= 0.1
    assert missed == 0


def test_small_discs_enlarge_as_their_curves_not_as_polygons():
    """Each edge pixel's chord matches its area, so a small disc's polyline has its vertices
    outside the circle (by half the sagitta) and its chords' middles inside; rasterised, its
    tile points fitted the polygon's corners, not the circle. Vertices on tight curves are
    pulled in and the curve through them drawn: discs of radius 2.5 to 6 enlarge (8x, edge
    band) 2.2 -> 1.6 dB short of their true outlines, radial RMS 0.021 -> 0.016 px."""
    from bixels import quality

    short, rms = [], []
    for seed in range(12):
        rng = np.random.default_rng(300 + seed)
        r, (cx, cy) = rng.uniform(2.5, 6), np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
        scene = scenes.Scene("disc", SIZE, SIZE, flat((0.2, 0.3, 0.6)),
                             (scenes.Shape((scenes.disk(cx, cy, r),), flat((0.8, 0.2, 0.1))),))
        pixels = (np.round(np.clip(scenes.render_truth(scene), 0, 1) * 255) / 255).astype(np.float32)
        truth = scenes.render_truth(scene, scale=8)
        band = quality.edge_band(scenes.boundaries(scene), truth.shape[:2], 8)
        found = bixels.detect_boundaries(pixels)
        psnr = {name: quality.psnr(bixels.render(bixels.make(pixels, boundaries=lines), 8), truth, band)
                for name, lines in (("found", found), ("true", scenes.boundaries(scene)))}
        short.append(psnr["true"] - psnr["found"])
        rms.append(np.sqrt(np.mean((np.hypot(*(dense(found) - (cx, cy)).T) - r) ** 2)))
    assert np.mean(short) <= 1.95 and np.mean(rms) <= 0.019, (np.mean(short), np.mean(rms))


@pytest.mark.parametrize("width", [1.5, 3.0])
def test_close_parallel_edges_are_both_found(width):
    a = 0.3
    n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    c, far = np.array([SIZE / 2 + 0.2, SIZE / 2 - 0.4]), 4 * SIZE
    corners = [c + far * t, c + far * t + width * n, c - far * t + width * n, c - far * t]
    pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.95, 0.9, 0.85)))])
    found = bixels.detect_boundaries(pixels)
    d, missed = errors(found, truth)
    assert d.mean() <= 0.015 and d.max() <= 0.05
    assert missed <= 0.01


@pytest.mark.parametrize("seed", range(4))
def test_both_sides_of_strokes_too_thin_for_a_line_a_block_are_found(seed):
    """A stroke 1.2 samples wide holds both its sides in every 3 x 3 block across it, so
    no one line fits: it is found as a band, its two sides."""
    rng = np.random.default_rng(seed)
    a, width = rng.uniform(0, math.pi), 1.2
    n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    c, far = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2), 4 * SIZE
    corners = [c + far * t, c + far * t + width * n, c - far * t + width * n, c - far * t]
    pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.95, 0.9, 0.85)))])
    found = bixels.detect_boundaries(pixels)
    d, missed = errors(found, truth)
    assert missed <= 0.02
    assert d.mean() <= 0.1 and d.max() <= 0.3  # the stroke's colour is its most covered pixel's


def test_thin_arcs_are_found_along_their_bends():
    """Half rings 1 to 1.4 samples wide, of inner radius 1.5 to 3 (the arch of a small "n",
    the bowl of an "a"): no straight band fits a 3 x 3 block of their bend, and a third of
    some went missing; a band bent as the ring fits it."""
    missed = []
    for seed in range(16):
        rng = np.random.default_rng(900 + seed)
        cx, cy = SIZE / 2 + rng.uniform(-0.5, 0.5, 2)
        r_in, width, a0 = rng.uniform(1.5, 3.0), rng.uniform(1.0, 1.4), rng.uniform(0, 2 * math.pi)
        ring = scenes.sector(cx, cy, r_in, r_in + width, a0, a0 + math.pi)
        pixels, truth = render([scenes.Shape((ring,), flat((0.95, 0.9, 0.85)))])
        d, share = errors(bixels.detect_boundaries(pixels), truth)
        assert d.mean() <= 0.15, (seed, d.mean())
        missed.append(share)
    # Before: 0.097 of their length missed on average, up to a third of one ring.
    assert np.mean(missed) <= 0.06, np.round(missed, 3)


def elbow(rng) -> np.ndarray:
    """A stroke 1.2 to 1.8 samples wide bent round a quarter circle of inner radius 0.8 to 2
    between two straight arms, cut square at both ends (the lower bowl of a small "s", an
    "L" drawn round)."""
    c = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
    r_in, width, a0 = rng.uniform(0.8, 2.0), rng.uniform(1.2, 1.8), rng.uniform(0, 2 * math.pi)
    u, v = np.array([math.cos(a0), math.sin(a0)]), np.array([-math.sin(a0), math.cos(a0)])
    sides = []
    for r in (r_in, r_in + width):
        bend = [c + r * (math.cos(t) * u + math.sin(t) * v) for t in np.linspace(0, math.pi / 2, 24)]
        sides.append([c + r * u - 6 * v, *bend, c + r * v - 6 * u])
    return scenes.polygon(*map(tuple, sides[0] + sides[1][::-1]))


def test_a_thin_strokes_bend_keeps_its_curves():
    """Where a thin stroke bends between straight arms, the judges of corners saw its other
    side in the pixels they weighed and put a corner across the stroke (the "s" of small
    print); a gap its rounded outside left was closed by its arms' crossing, a pixel out.
    Corners are now judged without the pixels another boundary comes near, and a gap's
    crossing only where it explains the pixels better than a straight join."""
    means, largest = [], []
    for seed in range(24):
        pixels, truth = render([scenes.Shape((elbow(np.random.default_rng(1300 + seed)),), flat((0.95, 0.9, 0.85)))])
        d, missed = errors(bixels.detect_boundaries(pixels), truth)
        assert missed <= 0.03, (seed, missed)
        means.append(d.mean()), largest.append(d.max())
    # Before: 0.035 on average; 0.33 the mean largest error, up to 1.09 px off.
    assert np.mean(means) <= 0.032, np.mean(means)
    assert np.mean(largest) <= 0.27 and max(largest) <= 0.8, np.round(largest, 2)


@pytest.mark.parametrize("noise, most_missed", [(0.0, 0.05), (0.01, 0.2)])
def test_an_outline_between_two_colours_is_found_on_both_sides(noise, most_missed):
    """A dark line 1.2 to 2 px wide between two colours (line art, a cartoon's outline): a
    pixel of its side facing one colour looked for the line's colour in the farthest pixel
    nearby, and took the other side's (78% of the sides were missed, 80% in noise). It is
    looked for on the way the pixel's colour lies from its region's (8% and 35% missed
    still). Where the two sides' colours are far from explaining a pixel the line's is
    looked for; and the far side's colour, read as a mixture of the line's and the near
    side's, bent the block out of any line: it counts as the line's colour beside it."""
    missed, means = [], []
    for seed in range(8):
        rng = np.random.default_rng(900 + seed)
        a, width = rng.uniform(0, math.pi), rng.uniform(1.2, 2.0)
        n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        c, far = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2), 4 * SIZE
        side = [c + far * t, c + far * t + far * n, c - far * t + far * n, c - far * t]
        line = [c + far * t, c + far * t + width * n, c - far * t + width * n, c - far * t]
        pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, side)),), flat((0.9, 0.75, 0.2))),
                                scenes.Shape((scenes.polygon(*map(tuple, line)),), flat((0.05, 0.05, 0.08)))],
                               noise, seed)
        d, share = errors(bixels.detect_boundaries(pixels), truth)
        missed.append(share), means.append(d.mean())
    assert np.mean(missed) <= most_missed, np.mean(missed)  # 0.012 clean, 0.067 in noise
    assert np.mean(means) <= 0.07, np.mean(means)  # 0.035, 0.032


def test_an_outlined_disc_keeps_both_sides_of_its_outline():
    """An orange disc in a dark ring 1.2 to 2 px wide, on blue: the ring's core colour is the
    mean of the pixels nearby more than half its colour, and those held the ground's blue
    too, beyond the ring (18% of the sides missed). Beside a third colour only those on the
    way to the core count."""
    missed = []
    for seed in range(6):
        rng = np.random.default_rng(seed)
        r, w = rng.uniform(8, 14), rng.uniform(1.2, 2.0)
        x, y = SIZE / 2 + rng.uniform(-1, 1), SIZE / 2 + rng.uniform(-1, 1)
        pixels, truth = render([scenes.Shape((scenes.disk(x, y, r),), flat((0.05, 0.05, 0.05))),
                                scenes.Shape((scenes.disk(x, y, r - w),), flat((0.95, 0.6, 0.1)))])
        d, share = errors(bixels.detect_boundaries(pixels), truth)
        missed.append(share)
        assert d.mean() <= 0.06, (seed, d.mean())
    assert np.mean(missed) <= 0.08, np.mean(missed)  # 0.030


def test_the_thin_end_of_a_wedge_takes_its_colour_from_farther_along():
    """Where a wedge is 0.6 to 1 px wide no pixel is pure in it, and its most covered
    pixel's colour, holding ground too, put a side up to 0.4 px out (mean 0.09 px). Its core
    is followed to where it is more than 2 px wide, and its colour taken there."""
    means = []
    for seed in range(12):
        rng = np.random.default_rng(400 + seed)
        opening = math.radians(rng.uniform(4.0, 5.0))
        direction = rng.uniform(-0.35, 0.35) + (math.pi / 2 if seed % 2 else 0)
        axis = np.array([math.cos(direction), math.sin(direction)])
        tip = np.array([SIZE / 2, SIZE / 2]) - 18 * axis + rng.uniform(-0.5, 0.5, 2)
        pixels, truth = render([scenes.Shape((scenes.wedge(tuple(tip), direction, 60.0, opening),),
                                             flat((0.8, 0.15, 0.1)))])
        found = dense(bixels.detect_boundaries(pixels))
        along = (found - tip) @ axis
        across = np.abs((found - tip) @ np.array([-axis[1], axis[0]]))
        reach = 2 * math.tan(opening / 2)  # the width per px from the tip
        thin = found[(along >= 0.6 / reach) & (along <= 1.0 / reach) & (across < 1.5)]
        assert len(thin) > 200, seed  # both sides found there
        means.append(cKDTree(dense(truth)).query(thin)[0].mean())
    assert np.mean(means) <= 0.035 and max(means) <= 0.06, np.round(means, 3)  # were 0.093 and 0.21


def test_no_boundary_is_found_twice():
    """Chords of two pixels (a wedge's thin end, both its sides; the notch of an "x") may end
    at the same two nodes. Each made an edge of its own: the segment was found twice, as
    lines of two points whose ends became junctions, and the outline they cut lost its
    corner placement there (an "x"'s notch stayed rounded, 0.16 px off)."""
    shapes = [scenes.Shape((scenes.wedge((6.3 + 9 * k, 40.2), -math.pi / 2 + 0.05 * k, 34.0, math.radians(3 + k)),),
                           flat((0.8, 0.15, 0.1))) for k in range(4)]
    for pixels in (render(shapes)[0], (np.round(np.clip(scenes.render_truth(scenes.scene("demo")), 0, 1) * 255) / 255)):
        lines = bixels.detect_boundaries(pixels.astype(np.float32))
        segments = [tuple(sorted((tuple(p), tuple(q)))) for line in lines for p, q in zip(line[:-1], line[1:])]
        assert len(segments) == len(set(segments)), len(segments) - len(set(segments))


def test_a_counter_too_small_for_a_region_keeps_its_sides_on_pixel_sides():
    """A letter's counter 3 or 4 px wide (the ground seen through it) has no smooth pixels
    of its own: its pure pixels take the ground's colour from the palette, the ink's beside
    them the core's for their other. Their step on the pixel side between them was lost, and
    with it about half of each counter's outline (two of twelve were missed whole)."""
    for seed in range(12):
        rng = np.random.default_rng(500 + seed)
        w, h = rng.integers(3, 5), rng.uniform(3.0, 4.5)
        x0, y0 = 20.5 + (rng.uniform(-0.5, 0.5) if seed % 3 == 2 else 0), 20 + rng.uniform(0, 1)
        counter = scenes.polygon((x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h))
        ink = scenes.polygon((12.3, 12.6), (35.4, 12.6), (35.4, 34.8), (12.3, 34.8))
        pixels, _ = render([scenes.Shape((ink, counter), flat((0.35, 0.25, 0.55)))])
        near, _ = cKDTree(dense(bixels.detect_boundaries(pixels))).query(dense([counter]))
        assert (near > 0.5).mean() <= 0.02 and near.mean() <= 0.08, (seed, (near > 0.5).mean(), near.mean())


def test_small_print_is_mostly_found():
    """Letters a few samples high leave no smooth pixels near most of their edges: the
    colours are then looked for farther out."""
    scene = scenes.scene("text")
    pixels = (np.round(np.clip(scenes.render_truth(scene), 0, 1) * 255) / 255).astype(np.float32)
    found = bixels.detect_boundaries(pixels)
    truth = dense(scenes.boundaries(scene))
    near, _ = cKDTree(dense(found)).query(truth)
    assert (near > 0.5).mean() <= 0.25  # 0.43 when colours were looked for in the 5 x 5 block only


def test_packed_strokes_far_from_smooth_pixels_are_found():
    """A grating of bars 2 to 2.6 px thick and 1.6 to 2 px apart, 14 px square: no pixel in
    it is smooth, and its middle is more than 4 px from the ground's smooth pixels. The
    ground's colour is looked for out to 8 px (with 4, 13% to 35% of the bars' sides were
    missed)."""
    distances = []
    for seed in range(8):
        rng = np.random.default_rng(seed)
        thick, gap = rng.uniform(2.0, 2.6), rng.uniform(1.6, 2.0)
        x0, y = 17 + rng.uniform(0, 1), 17 + rng.uniform(0, 1)
        x1, y_end = x0 + 14, y + 14
        bars = []
        while y + thick < y_end:
            bars.append(scenes.polygon((x0, y), (x1, y), (x1, y + thick), (x0, y + thick)))
            y += thick + gap
        pixels, truth = render([scenes.Shape(tuple(bars), flat((0.25, 0.1, 0.4)))])
        d, missed = errors(bixels.detect_boundaries(pixels), truth)
        assert missed <= 0.06, (seed, missed)
        distances.append(d)
    assert np.concatenate(distances).mean() <= 0.06


def test_loose_ends_of_small_letters_are_joined():
    """Letters about 10 px wide ("ee", "ae", "eye" at 30 offsets and sizes): where a straight
    side meets a curve (the bar of an "e" its eye), the chords stop short of both, up to 2
    px apart. Ends no other join takes are joined where their last chords cross (before:
    414 loose ends in all, and 9.1% of the outlines missed)."""
    ends, missed = 0, []
    for word in ("ee", "ae", "eye"):
        for seed in range(10):
            rng = np.random.default_rng(seed)
            loops = scenes.text(word, 8 + rng.uniform(0, 1), 30 + rng.uniform(0, 1), 9.5 * len(word) + rng.uniform(0, 2))
            pixels, truth = render([scenes.Shape(loops, flat((0.1, 0.12, 0.1)))])
            found = bixels.detect_boundaries(pixels)
            ends += sum(2 for line in found if np.any(np.asarray(line)[0] != np.asarray(line)[-1]))
            missed.append(errors(found, truth)[1])
    assert ends <= 360, ends  # 338
    assert np.mean(missed) <= 0.085, np.mean(missed)  # 0.079


def test_a_stroke_between_the_ground_and_a_counter_of_its_colour_is_found():
    """A "g" against a "d" (about 10 px wide): beside the stem no pixel is smooth, so the
    bowl's side looks out 4 px and finds the ground and the counter, two regions with no
    step between them. The stroke's own colour was looked for only beside one region, and
    the bowl's outer side was lost (9.5% of the outlines missed)."""
    missed, means = [], []
    for seed in range(10):
        rng = np.random.default_rng(seed)
        loops = scenes.text("dg", 4 + rng.uniform(0, 1), 30 + rng.uniform(0, 1), 19 + rng.uniform(0, 2))
        pixels, truth = render([scenes.Shape(loops, flat((0.07, 0.2, 0.1)))])
        d, share = errors(bixels.detect_boundaries(pixels), truth)
        missed.append(share), means.append(d.mean())
    assert np.mean(missed) <= 0.065, np.mean(missed)  # 0.052
    assert np.mean(means) <= 0.065, np.mean(means)  # 0.054


@pytest.mark.parametrize("seed", range(4))
def test_corners_and_needle_tips_are_found_where_their_sides_meet(seed):
    """A pixel's chord cuts straight across a corner inside it, and a needle's chords stop
    short of its tip: the straight sides, continued, put the corner back (they were up to
    0.65 px off on squares, and tips 2 px short)."""
    rng = np.random.default_rng(seed)
    a = rng.uniform(0, math.pi / 2)
    u, v = 8 * np.array([math.cos(a), math.sin(a)]), 8 * np.array([-math.sin(a), math.cos(a)])
    c = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
    square = [c + u + v, c - u + v, c - u - v, c + u - v]
    a, half, length = rng.uniform(0, 2 * math.pi), math.radians(rng.uniform(10, 25)), 16
    tip = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2) - length / 2 * np.array([math.cos(a), math.sin(a)])
    needle = [tip] + [tip + length * np.array([math.cos(a + s * half), math.sin(a + s * half)]) for s in (-1, 1)]
    for corners, near in ((square, 0.35), (needle[:1], 0.3)):
        shape = square if corners is square else needle
        pixels, _ = render([scenes.Shape((scenes.polygon(*map(tuple, shape)),), flat((0.9, 0.8, 0.3)))])
        points = np.concatenate([np.asarray(line) for line in bixels.detect_boundaries(pixels)])
        for corner in corners:
            assert np.hypot(*(points - corner).T).min() <= near


def stem_corners(seed: int, tilted: bool) -> list[np.ndarray]:
    """A stem 3.5 to 6 px wide and 10 to 16 tall at a random sub-pixel place, tilted up to
    1.7 degrees (or not)."""
    rng = np.random.default_rng(500 + seed)
    w, h = rng.uniform(3.5, 6), rng.uniform(10, 16)
    x0, y0 = 20 + rng.uniform(0, 1), 16 + rng.uniform(0, 1)
    a = rng.uniform(-0.03, 0.03) if tilted else 0.0
    c = np.array([x0 + w / 2, y0 + h / 2])
    turn = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    return [c + turn @ (np.array(p) - c) for p in ((x0, y0), (x0 + w, y0), (x0 + w, y0 + h), (x0, y0 + h))]


def test_the_square_ends_of_stems_keep_their_corners():
    """A stem's end a few pixels wide (an "i" or "l" of bold type): the 3 x 3 block of a
    pixel beside a corner holds the corner too, and the line fitting the whole block best
    leans towards it, so the end came out chamfered and bowed (corners 0.10 px off on
    average, 0.47 at worst; each outline's farthest point 0.19). A one-sided slope, over
    the two columns away from the corner, is exact there (0.05, 0.27; 0.09)."""
    corner_off, largest = [], []
    for seed in range(12):
        corners = stem_corners(seed, tilted=seed % 2 == 1)  # some a little off the pixel grid
        pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.9, 0.85, 0.7)))])
        found = bixels.detect_boundaries(pixels)
        d, missed = errors(found, truth)
        points = dense(found)
        assert missed == 0
        corner_off += [np.hypot(*(points - p).T).min() for p in corners]
        largest.append(d.max())
    assert np.mean(corner_off) <= 0.07 and np.mean(largest) <= 0.12, (np.mean(corner_off), np.mean(largest))


def test_low_contrast_stems_have_no_boundary_inside():
    """A stem of contrast about 0.2, a little off the pixel grid: beside a nearly pure pixel
    at its side, a smooth pixel's plane tilts, and carried on it put the stem's colour 5% of
    the contrast off, so a pure pixel inside read as a mixture and took a chord (a spur 1.3
    px into the stem). A clean pixel the same as its region's pixel beside it is pure."""
    for seed in range(12):
        corners = stem_corners(seed, tilted=True)
        pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, corners)),), flat((0.2, 0.15, 0.45)))])
        d, missed = errors(bixels.detect_boundaries(pixels), truth)
        assert d.max() <= 0.5 and missed == 0, (seed, d.max(), missed)


def test_sides_that_meet_beyond_a_stem_are_not_joined_across_it():
    """A narrowing counter ends at a stem (the lower bowl of a small "g"): its sides' chords
    stop short of the end and, continued, meet beyond the stem in the ground. They were
    joined there, a spike up to 3.5 px out through the stem; a tip is put only where the
    pixels beyond the cut show its triangle."""
    beyond = []
    for seed in range(12):
        rng = np.random.default_rng(700 + seed)
        cy, right = SIZE / 2 + rng.uniform(-0.5, 0.5), 40 + rng.uniform(-0.5, 0.5)
        end, apex, half = right - rng.uniform(1.0, 1.6), right + rng.uniform(2, 5), rng.uniform(1.5, 2.5)
        narrowed = half * (apex - end) / (apex - 22.0)
        hole = [(22.0, cy - half), (end, cy - narrowed), (end, cy + narrowed), (22.0, cy + half)]
        block = [(18, cy - 8), (right, cy - 8), (right, cy + 8), (18, cy + 8)]
        pixels, _ = render([scenes.Shape((scenes.polygon(*block),), flat((0.1, 0.12, 0.1))),
                            scenes.Shape((scenes.polygon(*hole),), flat((0.2, 0.3, 0.6)))])
        found = dense(bixels.detect_boundaries(pixels))
        beyond.append(found[np.abs(found[:, 1] - cy) < 4, 0].max() - right)
    # Before: 5 of 12 reached 1.3 to 3.5 px past the stem.
    assert max(beyond) <= 0.1, np.round(beyond, 2)


def test_a_counter_with_corners_between_a_curve_and_a_straight_side_is_closed():
    """A small half-disc counter (an "e"'s above its bar): no line fits the pixel at each
    of its corners, and a curve has no straight arm to meet, so its outline was left open
    there. Dangling ends are joined straight, through a corner or by a cap, where two flat
    colours either side of the join explain the pixels around it."""
    missed = []
    for seed in range(16):
        rng = np.random.default_rng(800 + seed)
        r, cx, cy = rng.uniform(1.6, 2.6), SIZE / 2 + rng.uniform(-0.5, 0.5), SIZE / 2 + rng.uniform(-0.5, 0.5)
        half = [(cx + r * math.cos(a), cy + r * math.sin(a)) for a in np.linspace(math.pi, 2 * math.pi, 25)]
        if seed % 2:  # the flat side above
            half = [(x, 2 * cy - y) for x, y in half]
        block = [(cx - 6, cy - 6), (cx + 6, cy - 6), (cx + 6, cy + 6), (cx - 6, cy + 6)]
        pixels, _ = render([scenes.Shape((scenes.polygon(*block),), flat((0.1, 0.12, 0.1))),
                            scenes.Shape((scenes.polygon(*half),), flat((0.78, 0.8, 0.82)))])
        d, _ = cKDTree(dense(bixels.detect_boundaries(pixels))).query(dense([np.asarray(half + half[:1])]))
        missed.append((d > 0.5).mean())
    assert np.mean(missed) <= 0.06, np.round(missed, 2)  # was 0.21


def test_the_corners_of_small_half_discs_are_put_where_their_sides_meet():
    """Half-discs of radius 2.5 to 5 at any angle (a "D", the bowl of an "e" meeting its bar):
    where the arc meets the straight side, a join through two corners, the straight side
    run on to the corner and a spike of no area out along the arc's last chord, explained
    the pixels as well as the corner alone, and was taken (1.3 px off); a vertex put out to
    the corner was refused, its own old segments taken for another boundary."""
    worst = []
    for seed in range(24):
        rng = np.random.default_rng(900 + seed)
        r, a0 = rng.uniform(2.5, 5), rng.uniform(0, 2 * math.pi)
        centre = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
        arc = [tuple(centre + r * np.array([math.cos(t), math.sin(t)])) for t in np.linspace(a0, a0 + math.pi, 200)]
        pixels, truth = render([scenes.Shape((scenes.polygon(*arc),), flat((0.8, 0.2, 0.1)))])
        found = dense(bixels.detect_boundaries(pixels))
        near_corner = np.linalg.norm(found[:, None] - np.array([arc[0], arc[-1]])[None], axis=2).min(1) < 1.5
        worst.append(cKDTree(dense(truth)).query(found[near_corner])[0].max())
    # Before: mean 0.36, worst 1.31
    assert np.mean(worst) <= 0.25 and max(worst) <= 0.6, np.round(worst, 2)


def test_a_stroke_end_on_a_pixel_side_is_found_beside_another_part_of_its_letter():
    """The lower terminal of the demo's "e" ends on a pixel side: pure pixels of the stroke
    beside pure pixels of the ground. The ground's pixels there see more than one region of
    the stroke's colour (the letter's smooth pixels fall apart into several), and took
    another as their other by chance, so no pixel pair was each pure against the other's
    region, and the cut (3 px of it) was lost. One of them pure against the other's region
    places it."""
    sc = scenes.scene("demo")
    pixels = (np.round(np.clip(scenes.render_truth(sc), 0, 1) * 255) / 255).astype(np.float32)
    truth = dense(scenes.boundaries(sc))
    cut = truth[(np.abs(truth[:, 0] - 64.49) < 0.1) & (truth[:, 1] > 51.3) & (truth[:, 1] < 54.2)]
    assert len(cut) > 100
    d, _ = cKDTree(dense(bixels.detect_boundaries(pixels))).query(cut)
    assert d.max() <= 0.05, d.max()  # before: 1.66


@pytest.mark.parametrize("seed", range(4))
def test_sides_on_pixel_sides_are_found_there(seed):
    """A rectangle whose top and bottom lie within a fiftieth of a pixel side (stems and bars
    snapped to the pixel grid): its pixels there are pure, and the boundary between two
    pure pixels is the side between them (the top was missing, the corners rounded)."""
    rng = np.random.default_rng(seed)
    x0, x1 = 14 + rng.uniform(0, 1), 33 + rng.uniform(0, 1)
    y0, y1 = 15.5 + rng.uniform(0, 0.02), 30.5 + rng.uniform(-0.02, 0)
    shape = scenes.Shape((scenes.polygon((x0, y0), (x1, y0), (x1, y1), (x0, y1)),), flat((0.25, 0.1, 0.4)))
    pixels, truth = render([shape])
    found = bixels.detect_boundaries(pixels)
    d, missed = errors(found, truth)
    assert len(found) == 1 and np.array_equal(found[0][0], found[0][-1])  # one closed loop
    assert missed == 0 and d.max() <= 0.05, (missed, d.max())
    points = np.asarray(found[0])
    for corner in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        assert np.hypot(*(points - corner).T).min() <= 0.1


def test_sides_just_inside_pixel_sides_are_found_whole():
    """A rectangle whose left and right sides lie 0.05 to 0.15 px inside pixel sides: the
    pixel next to each edge pixel is nearly pure, and its plane, carried on to the edge,
    had that bit of the other colour (the sides came out 0.03 px off), and the chords
    there ran on past the corners (the loop broke in pieces)."""
    found_all = []
    for seed in range(6):
        rng = np.random.default_rng(seed)
        inset = rng.uniform(0.05, 0.15, 2)
        x0, x1 = 14.5 + inset[0], 33.5 - inset[1]
        y0, y1 = 15 + rng.uniform(0, 1), 30 + rng.uniform(0, 1)
        shape = scenes.Shape((scenes.polygon((x0, y0), (x1, y0), (x1, y1), (x0, y1)),), flat((0.25, 0.1, 0.4)))
        pixels, truth = render([shape])
        found = bixels.detect_boundaries(pixels)
        d, missed = errors(found, truth)
        assert len(found) == 1 and np.array_equal(found[0][0], found[0][-1]), (seed, len(found))
        assert missed == 0, (seed, missed)
        found_all.append(d)
        points = np.asarray(found[0])
        for corner in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
            assert np.hypot(*(points - corner).T).min() <= 0.15, (seed, corner)
    d = np.concatenate(found_all)
    assert d.mean() <= 0.014, d.mean()


def test_stems_a_pixel_wide_on_the_pixel_grid_have_both_sides():
    """A stem 1.05 to 1.45 px wide whose one column is nearly all covered: that column is
    the stroke's core (its colour is the stroke's, as far as the pixels tell), pure beside
    the ground, so the side between them is a pixel side (the stems of small print had one
    side only)."""
    for seed in range(6):
        rng = np.random.default_rng(seed)
        width, x0 = rng.uniform(1.05, 1.45), 20.5 + rng.uniform(0.05, 0.2)
        y0, y1 = 12 + rng.uniform(0, 1), 34 + rng.uniform(0, 1)
        stem = scenes.polygon((x0, y0), (x0 + width, y0), (x0 + width, y1), (x0, y1))
        pixels, truth = render([scenes.Shape((stem,), flat((0.25, 0.1, 0.4)))])
        found = bixels.detect_boundaries(pixels)
        d, missed = errors(found, truth)
        assert len(found) == 1, (seed, len(found))
        # The core's colour is its own, a little short of the stroke's: the side beside it
        # is on the pixel side, up to 0.2 px off.
        assert missed <= 0.01 and d.mean() <= 0.2, (seed, missed, d.mean())


def test_the_ends_of_strokes_a_pixel_or_two_wide_are_capped():
    """A stroke's sides' chords stop short of its end (the end pixels mix the stroke with
    the ground on three sides): the sides, running on side by side, are joined by a cap
    as far on as the pixels put it (the stems of small print were open at their ends)."""
    found_all = []
    for seed in range(6):
        rng = np.random.default_rng(100 + seed)
        width, a = rng.uniform(1.2, 2.0), rng.uniform(0, 2 * math.pi)
        t, n = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        c = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
        stroke = [c - 9 * t - width / 2 * n, c + 9 * t - width / 2 * n, c + 9 * t + width / 2 * n, c - 9 * t + width / 2 * n]
        pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, stroke)),), flat((0.25, 0.1, 0.4)))])
        found = bixels.detect_boundaries(pixels)
        d, missed = errors(found, truth)
        assert len(found) == 1 and missed == 0, (seed, len(found), missed)
        found_all.append(d)
    d = np.concatenate(found_all)
    assert d.mean() <= 0.03 and d.max() <= 0.3, (d.mean(), d.max())


def test_strokes_too_short_for_straight_sides_are_capped():
    """A hyphen of small print, 2.6 to 3.6 px long and about a pixel wide: its sides'
    chords are too short for straight arms, so its ends are capped along their last chords
    (they were left open: half the outline missed). The sides lean a little and cross far
    beyond the cap; that crossing, with smooth pixels between, is no needle's tip."""
    missed_all, closed = [], 0
    for seed in range(12):
        rng = np.random.default_rng(200 + seed)
        length, width = rng.uniform(2.6, 3.6), rng.uniform(1.0, 1.4)
        a = rng.uniform(-0.2, 0.2) + (math.pi / 2 if seed % 2 else 0)
        t, n = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        c = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2)
        dash = [c - length / 2 * t - width / 2 * n, c + length / 2 * t - width / 2 * n,
                c + length / 2 * t + width / 2 * n, c - length / 2 * t + width / 2 * n]
        pixels, truth = render([scenes.Shape((scenes.polygon(*map(tuple, dash)),), flat((0.25, 0.1, 0.4)))])
        found = bixels.detect_boundaries(pixels)
        d, missed = errors(found, truth)
        assert missed <= 0.25 and d.max() <= 0.9, (seed, missed, d.max())
        missed_all.append(missed)
        closed += len(found) == 1 and np.array_equal(found[0][0], found[0][-1])
    assert np.mean(missed_all) <= 0.06 and closed >= 7, (np.mean(missed_all), closed)  # were 0.49 and 1


def test_corners_of_squares_whose_sides_lie_just_inside_pixels_are_put_where_the_pixels_show():
    """Squares whose sides lie 0.02 to 0.15 samples inside a pixel column or row (a letter's
    stem drawn on the pixel grid), flat and shaded: the corner's vertex, where the chords of
    the pixels beside it met, cut it by up to 0.1 px. Each vertex turning 30 degrees or more
    is moved along its bisector to where the pixels put it, no farther than 0.2 px past where
    its neighbours' lines cross (in shading, two flat colours took a spike 0.4 px out for a
    corner)."""
    largest = []
    for seed in range(32):
        rng = np.random.default_rng(1700 + seed)
        a, half = rng.uniform(-0.01, 0.01), float(rng.integers(4, 8))
        c = np.array([SIZE / 2, SIZE / 2]) + 0.5 + rng.uniform(0.02, 0.15, 2) * rng.choice([-1, 1], 2)
        t, n = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
        corners = [c + half * (sx * t + sy * n) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
        fill = (scenes.Gradient((0, 0), (SIZE, SIZE * 0.3), (0.1, 0.1, 0.45), (0.45, 0.05, 0.2)) if seed % 2
                else flat((0.15, 0.1, 0.4)))
        pixels, _ = render([scenes.Shape((scenes.polygon(*map(tuple, corners)),), fill)])
        found = cKDTree(dense(bixels.detect_boundaries(pixels)))
        largest.append(max(found.query(k)[0] for k in corners))
    # Before: 0.058 on average (now 0.042); the spike put the largest at 0.4.
    assert np.mean(largest) <= 0.048 and max(largest) <= 0.15, (np.mean(largest), np.round(largest, 2))


def test_a_stub_off_a_straight_side_is_put_square():
    """A stub less than a pixel deep off a stem's side (a crossbar's end beside its stem,
    a serif): each pixel's chord follows the stub's mean depth over it, so the side bulged
    out in a wedge. It is put square where the pixels agree (the wedge was up to 0.43 px
    off the true stub; the stub of small print's "t" enlarged 8x cost the text scene
    0.13 dB)."""
    largest = []
    for seed in range(16):
        rng = np.random.default_rng(300 + seed)
        width, x0, y0 = rng.uniform(2.2, 3.0), 20.5 + rng.uniform(-0.5, 0.5), 12 + rng.uniform(0, 1)
        y1, top, high, deep = y0 + 14, y0 + 6 + rng.uniform(0, 1), rng.uniform(0.8, 1.1), rng.uniform(0.6, 1.0)
        if seed % 2:  # off the left side
            outline = [(x0, y0), (x0 + width, y0), (x0 + width, y1), (x0, y1), (x0, top + high), (x0 - deep, top + high),
                       (x0 - deep, top), (x0, top)]
        else:
            outline = [(x0, y0), (x0 + width, y0), (x0 + width, top), (x0 + width + deep, top),
                       (x0 + width + deep, top + high), (x0 + width, top + high), (x0 + width, y1), (x0, y1)]
        pixels, truth = render([scenes.Shape((scenes.polygon(*outline),), flat((0.25, 0.1, 0.4)))])
        found = dense(bixels.detect_boundaries(pixels))
        near_stub = found[np.abs(found[:, 1] - (top + high / 2)) < 1.5]
        largest.append(cKDTree(dense(truth)).query(near_stub)[0].max())
    largest = np.array(largest)
    # Before: 3 of 16 within 0.3 px, 0.34 px on average.
    assert (largest <= 0.3).sum() >= 7 and largest.mean() <= 0.29, largest.round(3)


@pytest.mark.parametrize("radius", [1.5, 2.0, 2.5])
def test_rounded_corners_are_not_put_back_sharp(radius):
    """A rounded corner's chords cut it much as a sharp corner's do; the pixels near it tell
    them apart (misfit of two flat colours either side, sharp against as found)."""
    rng = np.random.default_rng(int(radius * 10))
    distances = []
    for _ in range(3):
        c, a = np.array([SIZE / 2, SIZE / 2]) + rng.uniform(-0.5, 0.5, 2), rng.uniform(0, math.pi / 2)
        loop = []
        for k, (sx, sy) in enumerate([(1, 1), (-1, 1), (-1, -1), (1, -1)]):
            t = np.linspace(k * math.pi / 2, (k + 1) * math.pi / 2, 24)
            loop += list(zip(sx * (12 - radius) + radius * np.cos(t), sy * (8 - radius) + radius * np.sin(t)))
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        loop = [tuple(c + rot @ p) for p in loop]
        pixels, truth = render([scenes.Shape((scenes.polygon(*loop),), flat((0.9, 0.8, 0.3)))])
        distances.append(errors(bixels.detect_boundaries(pixels), truth)[0])
    d = np.concatenate(distances)
    assert d.mean() <= 0.02 and np.percentile(d, 99) <= 0.3, (d.mean(), np.percentile(d, 99))


def test_a_thin_stroke_takes_its_own_colour_not_another_regions():
    """A wedge's thin end is far from its inside, and its colour varies along it: another
    region's colour that does not explain its pixels is not taken for it (half of the
    thin end was missed)."""
    for seed in range(4):
        rng = np.random.default_rng(seed)
        tip = (4.0, SIZE / 2 + rng.uniform(-2, 2))
        loop = scenes.wedge(tip, rng.uniform(-0.05, 0.05), 44.0, math.radians(8))
        wedge = scenes.Shape((loop,), scenes.Gradient(tip, tuple(loop[1:3].mean(0)), (0.65, 0.45, 0.05), (0.35, 0.20, 0.02)))
        other = scenes.Shape((scenes.disk(36, 8, 4),), flat((0.47, 0.07, 0.06)))
        pixels, truth = render([wedge, other])
        d, missed = errors(bixels.detect_boundaries(pixels), truth)
        assert missed <= 0.12 and d.mean() <= 0.08


def test_a_stroke_thinner_than_a_pixel_takes_its_colour_from_where_it_is_wide():
    """A stroke 0.7 to 0.95 px wide leaving a shaded square (too shaded for the palette):
    its colour is the square's, carried on to it, not its most covered pixel's (which holds
    some of the ground: the sides came out 0.07 to 0.4 px off). Astride a pixel side, no
    pixel of it is half covered, and it is still found."""
    for seed in range(8):
        rng = np.random.default_rng(seed)
        w, y0, x0 = rng.uniform(0.7, 0.95), 24 + rng.uniform(0, 1), 12.3 + rng.uniform(0, 1)
        y0 -= w / 2
        block = scenes.polygon((x0, y0 - 6), (x0 + 10, y0 - 6), (x0 + 10, y0 + 6), (x0, y0 + 6))
        stroke = scenes.polygon((x0 + 9.5, y0), (x0 + 17, y0), (x0 + 17, y0 + w), (x0 + 9.5, y0 + w))
        shaded = scenes.Gradient((x0, y0 - 6), (x0, y0 + 6), (0.8, 0.2, 0.1), (0.6, 0.1, 0.3))
        pixels, truth = render([scenes.Shape((block,), shaded), scenes.Shape((stroke,), shaded)])
        found = dense(bixels.detect_boundaries(pixels))
        along = found[(found[:, 0] > x0 + 11) & (found[:, 0] < x0 + 16)]  # the stroke's sides
        assert len(along), seed
        d, _ = cKDTree(dense(truth)).query(along)
        assert d.mean() <= 0.06, (seed, w, d.mean())  # 0.010 to 0.056


def test_a_t_junction_is_found_where_the_three_colours_meet():
    c, far = np.array([SIZE / 2 + 0.3, SIZE / 2 - 0.2]), 4 * SIZE
    top = scenes.polygon(tuple(c), (c[0] + far, c[1]), (c[0] + far, c[1] - far), (c[0], c[1] - far))
    bottom = scenes.polygon(tuple(c), (c[0], c[1] + far), (c[0] + far, c[1] + far), (c[0] + far, c[1]))
    pixels, truth = render([scenes.Shape((top,), flat((0.9, 0.3, 0.3))), scenes.Shape((bottom,), flat((0.3, 0.8, 0.3)))])
    found, report = bixels.detect_boundaries(pixels, return_report=True)
    d, missed = errors(found, truth)
    assert d.mean() <= 0.02 and d.max() <= 0.5
    assert missed <= 0.02
    # One junction, the three arms' shared end, near where the colours meet.
    ends = [tuple(p) for a in found for p in (a[0], a[-1])]
    shared = [e for e in set(ends) if ends.count(e) == 3]
    assert report["junctions"] == 1 and len(shared) == 1
    assert np.hypot(*(np.array(shared[0]) - c)) <= 0.35


def test_arms_the_chords_leave_short_of_a_line_end_on_it():
    """Ts at random angles: where the corner pixels mix three colours the chords of the stem
    stop short of the bar; its end runs on to the bar. Most come out as one junction of
    three arms near the true one (the rest as two junctions close together)."""
    joined = 0
    for angle in np.random.default_rng(5).uniform(-1.5, 1.5, 12):
        c, far = np.array([SIZE / 2 + 0.3, SIZE / 2 - 0.2]), 4 * SIZE
        n, t = np.array([math.cos(angle), math.sin(angle)]), np.array([-math.sin(angle), math.cos(angle)])
        top = scenes.polygon(*map(tuple, [c - far * t, c + far * t, c + far * t - far * n, c - far * t - far * n]))
        right = scenes.polygon(*map(tuple, [c, c + far * t, c + far * t + far * n, c + far * n]))
        pixels, truth = render([scenes.Shape((top,), flat((0.9, 0.3, 0.3))),
                                scenes.Shape((right,), flat((0.3, 0.8, 0.3)))])
        found, report = bixels.detect_boundaries(pixels, return_report=True)
        ends = [tuple(p) for a in found for p in (a[0], a[-1])]
        shared = [e for e in set(ends) if ends.count(e) == 3]
        joined += report["junctions"] == 1 and len(shared) == 1 and np.hypot(*(np.array(shared[0]) - c)) <= 0.35
        d, missed = errors(found, truth)
        assert d.mean() <= 0.03 and missed <= 0.02
    assert joined >= 8


@pytest.mark.parametrize("noise, mean, largest, missed_share", [(0.01, 0.03, 0.3, 0.1), (0.03, 0.06, 0.5, 0.5)])
@pytest.mark.parametrize("seed", range(4))
def test_noise_moves_edges_little_and_adds_no_boundaries(seed, noise, mean, largest, missed_share):
    rng = np.random.default_rng(100 + seed)
    pixels, truth = render([half_plane(rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5))], noise=noise,
                           seed=seed)
    found, report = bixels.detect_boundaries(pixels, return_report=True)
    assert report["noise"] == pytest.approx(noise, rel=0.35)
    d, missed = errors(found, truth)
    assert d.mean() <= mean and d.max() <= largest  # nothing far from the edge
    assert missed <= missed_share


@pytest.mark.parametrize("noise", [0.01, 0.03])
def test_noisy_edges_along_pixel_rows_keep_their_steps_on_pixel_sides(noise):
    """An edge within 3 degrees of a pixel row or column runs for pixels on end near a pixel
    side, where the pixels either side are pure within the noise: the step between them was
    found in clean pixels only, and in noise of 0.03 a sixth of such edges was missed (a
    quarter of one), enlarged as blurred pixels. Put on the pixel side, it lies within the
    noise's margin of the edge."""
    missed, means, largest = [], [], []
    for seed in range(8):
        rng = np.random.default_rng(600 + seed)
        angle = rng.uniform(-3, 3) * math.pi / 180 + (seed % 4) * math.pi / 2
        pixels, truth = render([half_plane(angle, rng.uniform(-0.5, 0.5))], noise=noise, seed=seed)
        d, share = errors(bixels.detect_boundaries(pixels), truth)
        missed.append(share), means.append(d.mean()), largest.append(d.max())
    assert np.mean(missed) <= 0.01, np.round(missed, 3)  # 0, 0 (0.021, 0.17 on clean pixels only)
    assert np.mean(means) <= 0.04 and max(largest) <= 0.2, (np.mean(means), max(largest))  # 0.024, 0.12


def test_jpeg_pixels_give_boundaries_near_the_edges():
    """JPEG's blocks and ringing: the chroma, subsampled, is weighed less than the luma, and
    each pixel's error grows with the step near it, so block steps of the chroma alone are
    no boundaries. Pooled over the scenes; small discs are still partly missed."""
    rng = np.random.default_rng(0)
    shapes = [half_plane(rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5)) for _ in range(4)]
    shapes += [scenes.Shape((scenes.disk(SIZE / 2 + 0.3, SIZE / 2 - 0.2, r),), flat((0.9, 0.4, 0.2))) for r in (3, 6, 12)]
    distances, missed = [], []
    for shape in shapes:
        pixels, truth = render([shape])
        d, m = errors(bixels.detect_boundaries(jpeg_80(pixels)), truth)
        distances.append(d)
        missed.append(m)
    d = np.concatenate(distances)
    assert np.median(d) <= 0.06 and np.percentile(d, 90) <= 0.3 and (d <= 0.5).mean() >= 0.97
    assert np.mean(missed) <= 0.25


def test_small_discs_in_jpeg_are_not_found_small():
    """JPEG's 4:2:0 chroma is blurred, and a blur draws a curved edge in: positions come
    from the luma first (discs of radius 4 and 6 were 0.16 and 0.09 px small). A disc too
    small for smooth pixels inside takes its colour from its inside pixels, not its
    farthest one, which ringing lifts (radius 3 was 0.26 px small)."""
    for radius, least in ((3.0, -0.2), (4.0, -0.08), (6.0, -0.08)):
        for k in range(4):
            cx, cy = SIZE / 2 + 0.3 + 0.17 * k, SIZE / 2 - 0.2 + 0.11 * k
            pixels, _ = render([scenes.Shape((scenes.disk(cx, cy, radius),), flat((0.9, 0.4, 0.2)))])
            p = dense(bixels.detect_boundaries(jpeg_80(pixels)))
            assert np.mean(np.hypot(p[:, 0] - cx, p[:, 1] - cy) - radius) >= least


def test_jpeg_edges_of_chroma_mostly_are_still_found():
    """Chroma is weighed down in JPEG pixels, never ignored: an orange disc on blue of nearly
    one luma is found, if less precisely than a luma edge."""
    disc = scenes.Shape((scenes.disk(SIZE / 2 + 0.3, SIZE / 2 - 0.2, 9.0),), flat((0.6, 0.3, 0.0)))
    pixels, truth = render([disc])  # luma 0.355 on the background's 0.304
    d, missed = errors(bixels.detect_boundaries(jpeg_80(pixels)), truth)
    assert np.median(d) <= 0.3 and (d <= 0.5).mean() >= 0.75 and missed <= 0.15


def test_clean_edges_of_chroma_alone_are_found():
    """The chroma is weighed down only where it departs from the luma (JPEG); on clean pixels
    an edge between two colours of one luma is found as well as any."""
    disc = scenes.Shape((scenes.disk(SIZE / 2 + 0.3, SIZE / 2 - 0.2, 9.0),), flat((0.5, 0.2, 0.4)))
    pixels, truth = render([disc])  # luma 0.313 on the background's 0.304
    d, missed = errors(bixels.detect_boundaries(pixels), truth)
    assert d.mean() <= 0.02 and missed == 0


def test_make_takes_the_detected_boundaries():
    pixels, truth = render([scenes.Shape((scenes.disk(20.2, 24.7, 9.0),), flat((0.9, 0.4, 0.2)))])
    found = bixels.detect_boundaries(pixels)
    img = bixels.make(pixels, boundaries=found)
    np.testing.assert_array_equal(img.codes, bixels.rasterize(found, SIZE, SIZE).codes)
    assert img.has_boundaries()
    assert np.abs(bixels.render(img) - pixels).max() < 2e-3  # make reproduces the pixels


def test_a_smooth_image_has_no_boundaries():
    y, x = np.mgrid[0:SIZE, 0:SIZE] / SIZE
    pixels = np.stack([x, y, 0.5 * (x + y)], -1).astype(np.float32)
    assert bixels.detect_boundaries(pixels) == []


@pytest.mark.parametrize("option, value, message", [
    ("contrast", 0.0, "contrast must be a positive number"),
    ("min_length", -1.0, "min_length must be 0 or more"),
    ("min_region", 0, "min_region must be 1 or more"),
])
def test_options_out_of_range_are_refused(option, value, message):
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.detect_boundaries(np.zeros((4, 4), np.float32), **{option: value})


def test_make_detects_when_asked_and_the_command_when_given_no_boundaries(tmp_path):
    import subprocess
    import sys

    pixels, _ = render([scenes.Shape((scenes.disk(20.2, 24.7, 9.0),), flat((0.9, 0.4, 0.2)))])
    by_hand = bixels.make(pixels, boundaries=bixels.rasterize(bixels.detect_boundaries(pixels), SIZE, SIZE))
    asked = bixels.make(pixels, boundaries=bixels._core.DETECT_BOUNDARIES)
    np.testing.assert_array_equal(asked.codes, by_hand.codes)
    bixels.write_pixels(tmp_path / "in.png", pixels)
    for extra, detected in [((), True), (("-b", "detect", "--detect-threshold", "0.06"), True),
                            (("--no-detect",), False)]:
        done = subprocess.run([sys.executable, "-m", "bixels", "make", str(tmp_path / "in.png"), *extra,
                               "-o", str(tmp_path / "out.bxl")], capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert ("detected 1 boundaries" in done.stdout) == detected
        img = bixels.read(tmp_path / "out.bxl")
        assert img.has_boundaries() == detected
        if detected:
            np.testing.assert_array_equal(img.codes, by_hand.codes)
    done = subprocess.run([sys.executable, "-m", "bixels", "make", str(tmp_path / "in.png"), "--no-detect",
                           "--detect-threshold", "0.1", "-o", str(tmp_path / "x.bxl")], capture_output=True, text=True)
    assert done.returncode == 1 and "--detect-threshold tunes detected boundaries" in done.stderr
