"""bixels.scenes: area-sampled truth against analytic coverage, consistency across scales,
boundaries where the colours jump, and the SVG they are written to."""

import math

import numpy as np
import pytest
from matplotlib.path import Path
from scipy.integrate import quad
from scipy.spatial import cKDTree

import bixels
from bixels import scenes


def flat(value):
    c = (value,) * 3
    return scenes.Gradient((0, 0), (1, 0), c, c)


def one_shape_scene(loop, width=24, height=16):
    return scenes.Scene("test", width, height, flat(0.0), (scenes.Shape((loop,), flat(1.0)),))


def pixel_squares(width, height, scale):
    """Sample-coordinate corners (x0, x1, y0, y1) of each output pixel, by the spec's convention."""
    u = np.arange(round(width * scale))
    v = np.arange(round(height * scale))
    return u / scale - 0.5, (u + 1) / scale - 0.5, v / scale - 0.5, (v + 1) / scale - 0.5


def clipped_ramp_integral(t):
    """Antiderivative of clip(t, 0, 1)."""
    return np.where(t < 0, 0.0, np.where(t > 1, t - 0.5, t * t / 2))


@pytest.mark.parametrize("scale, q", [(1, 32), (4, 8)])
def test_half_plane_coverage_is_the_analytic_area(scale, q):
    a, b = 10.3, 0.37  # the shape is x > a + b y
    loop = scenes.polygon((a - 5 * b, -5), (40, -5), (40, 25), (a + 25 * b, 25))
    got = scenes.render_truth(one_shape_scene(loop), scale=scale, supersample=q)[:, :, 0]

    x0, x1, y0, y1 = pixel_squares(24, 16, scale)
    h = 1 / scale  # pixel side in samples
    # Area of {x > a + b y} in [x0, x1] x [y0, y1]: the covered width is h clip((x1 - a - b y) / h),
    # integrated over y in closed form.
    c = (x1[None, :] - a) / h
    area = h * h * (clipped_ramp_integral(c - b * y0[:, None] / h)
                    - clipped_ramp_integral(c - b * y1[:, None] / h)) / b
    exact = area / (h * h)
    # Sub-sample centres miss at most half a sub-sample per crossing row, and the row
    # midpoints miss the clipped ramp's kink by b / q^2.
    assert np.abs(got - exact).max() <= 1 / (2 * q) + b / q ** 2
    assert np.array_equal(got[exact == 0], np.zeros((exact == 0).sum(), np.float32))
    assert np.array_equal(got[exact == 1], np.ones((exact == 1).sum(), np.float32))


def test_disk_coverage_is_the_analytic_area():
    cx, cy, r, q = 11.2, 7.7, 5.3, 32
    got = scenes.render_truth(one_shape_scene(scenes.disk(cx, cy, r)), supersample=q)[:, :, 0]

    def area(x0, x1, y0, y1):
        def height(x):
            half = math.sqrt(max(r * r - (x - cx) ** 2, 0.0))
            return max(0.0, min(y1, cy + half) - max(y0, cy - half))
        lo, hi = max(x0, cx - r), min(x1, cx + r)
        return quad(height, lo, hi, epsabs=1e-10)[0] if lo < hi else 0.0

    x0, x1, y0, y1 = pixel_squares(24, 16, 1)
    exact = np.array([[area(x0[i], x1[i], y0[j], y1[j]) for i in range(24)] for j in range(16)])
    # As for a straight edge, per crossing; a chord may cross a pixel twice; the polygon
    # stands within FLATTEN_TOLERANCE of the circle.
    assert np.abs(got - exact).max() <= 1 / q + 2 * scenes.FLATTEN_TOLERANCE


def test_box_downsampling_the_4x_truth_gives_the_1x_truth():
    demo = scenes.scene("demo")
    one = scenes.render_truth(demo, scale=1)
    four = scenes.render_truth(demo, scale=4)
    assert four.shape == (4 * demo.height, 4 * demo.width, 3)
    down = four.reshape(demo.height, 4, demo.width, 4, 3).mean((1, 3))
    assert np.abs(down - one).max() <= 1e-3


def matplotlib_contains(shape, points):
    """An independent even-odd inside test: the parity of matplotlib's point-in-polygon over
    the shape's loops (matplotlib itself fills a compound path as the union of its loops)."""
    return sum(Path(a, closed=True).contains_points(points).astype(int) for a in shape.loops) % 2 == 1


def test_the_fill_agrees_with_matplotlib_on_glyphs_with_holes():
    text = scenes.scene("text")
    got = scenes.render_truth(text, supersample=1)  # point samples at the samples
    x0, x1, y0, y1 = pixel_squares(text.width, text.height, 1)
    xs, ys = np.meshgrid((x0 + x1) / 2, (y0 + y1) / 2)
    for shape in text.shapes:
        inside = matplotlib_contains(shape, np.column_stack([xs.ravel(), ys.ravel()])).reshape(xs.shape)
        painted = np.abs(got - shape.colour(xs, ys)).max(-1) < 1e-5
        assert inside.sum() > 50
        assert np.array_equal(painted, inside)


def densely(loop, spacing=0.05):
    seg = loop[1:] - loop[:-1]
    n = np.maximum(1, np.ceil(np.hypot(*seg.T) / spacing)).astype(int)
    return np.concatenate([loop[k] + np.linspace(0, 1, n[k], endpoint=False)[:, None] * seg[k]
                           for k in range(len(seg))])


@pytest.mark.parametrize("name", scenes.NAMES)
def test_named_scenes_hold_disjoint_shapes_inside_the_image(name):
    scene = scenes.scene(name)
    bounds = scenes.boundaries(scene)
    assert all(a.shape[1] == 2 and np.array_equal(a[0], a[-1]) for a in bounds)
    pts = np.concatenate(bounds)
    assert pts.min() >= 0 and pts[:, 0].max() <= scene.width - 1 and pts[:, 1].max() <= scene.height - 1
    outlines = [np.concatenate([densely(a) for a in s.loops]) for s in scene.shapes]
    for i in range(len(outlines)):
        for j in range(i):
            # Outlines over a sample apart, and neither shape inside the other: disjoint.
            assert cKDTree(outlines[j]).query(outlines[i])[0].min() > 1.0
            assert not matplotlib_contains(scene.shapes[j], outlines[i][:1])[0]
            assert not matplotlib_contains(scene.shapes[i], outlines[j][:1])[0]


@pytest.mark.parametrize("name", scenes.NAMES)
def test_the_colours_jump_across_every_boundary_and_nowhere_else(name):
    scene = scenes.scene(name)
    bounds = scenes.boundaries(scene)
    # Across: points just either side of every segment's midpoint differ.
    for a in bounds:
        mid = (a[1:] + a[:-1]) / 2
        d = a[1:] - a[:-1]
        normal = np.column_stack([-d[:, 1], d[:, 0]]) / np.hypot(d[:, 0], d[:, 1])[:, None]
        keep = np.hypot(d[:, 0], d[:, 1]) > 1e-3
        left = scenes.colour_at(scene, *(mid + 1e-3 * normal)[keep].T)
        right = scenes.colour_at(scene, *(mid - 1e-3 * normal)[keep].T)
        assert np.abs(left - right).max(-1).min() > 0.05
    # Nowhere else: neighbouring point samples differ by more than the gradients allow only
    # where a boundary passes within a pixel of both.
    scale = 2
    img = scenes.render_truth(scene, scale=scale, supersample=1)
    near = scenes.pixels_near(bounds, img.shape[:2], scale, 1.0)
    jump_x = np.abs(np.diff(img, axis=1)).max(-1) > 0.05
    jump_y = np.abs(np.diff(img, axis=0)).max(-1) > 0.05
    assert jump_x.any() and jump_y.any()
    assert np.all((near[:, 1:] & near[:, :-1])[jump_x])
    assert np.all((near[1:] & near[:-1])[jump_y])


def test_the_svg_holds_the_boundaries_in_pixel_units(tmp_path):
    # svgelements (a test dependency only) is an SVG reader independent of bixels' own.
    import svgelements

    scene = scenes.scene("demo")
    out = tmp_path / "demo.svg"
    scenes.write_svg(scene, out)
    svg = svgelements.SVG.parse(str(out))
    assert (svg.width, svg.height) == (scene.width, scene.height)
    read = []
    for path in svg.elements():
        if isinstance(path, svgelements.Path):
            pts = [(seg.end.x, seg.end.y) for seg in path.segments()
                   if isinstance(seg, (svgelements.Move, svgelements.Line, svgelements.Close))]
            read.append(np.array(pts) - 0.5)  # SVG point (u, v) is sample point (u - 0.5, v - 0.5)
    bounds = scenes.boundaries(scene)
    assert len(read) == len(bounds)
    for got, want in zip(read, bounds):
        assert got.shape == want.shape
        assert np.abs(got - want).max() < 1e-12
    assert [p.name for p in tmp_path.iterdir()] == ["demo.svg"]  # no temporary left behind


def test_unknown_scene_names_the_scenes():
    with pytest.raises(ValueError, match="shapes, text, wedges, spokes, icon, demo"):
        scenes.scene("nope")


def test_text_without_matplotlib_names_the_extra(monkeypatch):
    import sys

    for name in [m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import fails as if not installed
    with pytest.raises(bixels.BixelsError, match=r"pip install 'bixels\[demo\]'"):
        scenes.text("Hi", 1.0, 10.0, 20.0)
