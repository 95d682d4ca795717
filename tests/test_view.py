"""The viewer page (bixels view) in a real headless Chromium with software WebGL2: its
pictures against bixels.render of the same views, its interaction, the boundary overlay,
the split view, the exported page from file://, and its refusals."""

from __future__ import annotations

import math
import threading

import numpy as np
import pytest
from playwright.sync_api import sync_playwright

import bixels
from bixels import _core, scenes, view
from support.browser import launch, open_view, screenshot, view_fragment, wait_drawn

CANVAS = (320, 240)


def patch_zoo(point_bits: int = 3, model: str = "area", seed: int = 3) -> bixels.BixelImage:
    """Smooth colours under random codes: every patch kind, junctions and dangling ends."""
    rng = np.random.default_rng(seed)
    h, w = 18, 24
    y, x = np.mgrid[0:h, 0:w]
    samples = np.stack([0.5 + 0.3 * np.sin(x / 3.0 + c) * np.cos(y / 4.0) for c in range(3)], -1)
    samples += 0.15 * rng.random(samples.shape)
    limit = 1 << (2 * point_bits + 2)
    codes = rng.integers(0, limit, (h, w)).astype(bixels.code_dtype(point_bits))
    return bixels.BixelImage(samples.astype(np.float32), codes, model=model, point_bits=point_bits)


def region_kinds(img: bixels.BixelImage) -> set[str]:
    """The patch kinds the view tables hold: sectors by corner count, dangling ends,
    junctions by cut count (from the records' cut sides and crossings)."""
    _, records = _core.view_tables(img, 3)
    kinds = set()
    for r in records:
        cuts, count = int(r[0, 2]), int(r[0, 3])
        if count == 1:
            kinds.add("dangling end")
            continue
        if count >= 3:
            kinds.add(f"junction of {count}")
        c = [r[1, s] for s in range(4) if cuts >> s & 1]
        for k in range(len(c)):
            lo, hi = c[k], c[k + 1] if k + 1 < len(c) else c[0] + 4
            corners = sum(1 for corner in range(8) if lo < corner < hi)
            kinds.add(f"{corners} corners")
    return kinds


@pytest.fixture(scope="module")
def playwright():
    with sync_playwright() as p:
        yield p


@pytest.fixture(scope="module")
def browser(playwright):
    b = launch(playwright)
    yield b
    b.close()


@pytest.fixture(scope="module")
def page(browser):
    page = browser.new_page(viewport={"width": CANVAS[0], "height": CANVAS[1]}, device_scale_factor=1)
    yield page
    page.close()


@pytest.fixture(scope="module")
def zoo_page(tmp_path_factory):
    path = tmp_path_factory.mktemp("view") / "zoo.html"
    img = patch_zoo()
    view.export_page(img, "zoo", str(path))
    return img, path.as_uri()


def compare_with_render(page, img, url, zoom, ox, oy, near_radius=2.0):
    """Screenshot of the view showing render pixel (u + ox, v + oy) at screen (u, v), against
    bixels.render of those pixels: (PSNR, largest difference away from boundaries, count)."""
    open_view(page, url + "#" + view_fragment(zoom, ox, oy, CANVAS, transfer="none"))
    shot = screenshot(page).astype(float)
    out_w, out_h = _core.render_size(img, zoom)
    x0, y0 = max(ox, 0), max(oy, 0)
    x1, y1 = min(ox + CANVAS[0], out_w), min(oy + CANVAS[1], out_h)
    # The image covers sample coordinates [-0.5, W - 0.5); pixels whose centre lies past it
    # show the background.
    x1 = min(x1, math.floor((img.width - 0.5 + 0.5) * zoom - 0.5) + 1)
    y1 = min(y1, math.floor((img.height - 0.5 + 0.5) * zoom - 0.5) + 1)
    want = np.clip(np.round(bixels.render(img, zoom, roi=(x0, y0, x1, y1)) * 255), 0, 255)
    got = shot[y0 - oy:y1 - oy, x0 - ox:x1 - ox]
    near = scenes.pixels_near(bixels.boundaries(img), (out_h, out_w), zoom, near_radius)[y0:y1, x0:x1]
    error = np.abs(got - want)
    mse = np.mean((error / 255) ** 2)
    psnr = 10 * math.log10(1 / mse) if mse > 0 else math.inf
    away = error[~near]
    return psnr, (away.max() if away.size else 0.0), got.shape[0] * got.shape[1]


def test_the_scene_holds_every_patch_kind():
    kinds = region_kinds(patch_zoo())
    for kind in ("1 corners", "2 corners", "3 corners", "dangling end", "junction of 3", "junction of 4"):
        assert kind in kinds


@pytest.mark.parametrize("zoom, ox, oy", [
    (1, -40, -30),     # the whole image and the background round it
    (3.7, 10, 5),
    (3.7, -100, 20),   # across the image's left edge
    (8, 40, 30),
    (40, 300, 200),
    (40, 640, 420),    # across the image's bottom-right corner
])
def test_views_match_render(page, zoo_page, zoom, ox, oy):
    img, url = zoo_page
    psnr, largest_away, pixels = compare_with_render(page, img, url, zoom, ox, oy)
    assert pixels > 100
    assert psnr >= 40
    assert largest_away <= 3


@pytest.mark.parametrize("point_bits, model", [(6, "area"), (3, "paper")])
def test_finer_points_and_the_paper_model(page, tmp_path, point_bits, model):
    img = patch_zoo(point_bits, model, seed=5)
    path = tmp_path / "zoo.html"
    view.export_page(img, "zoo", str(path))
    for zoom, ox, oy in [(1, -40, -30), (8, 40, 30), (40, 300, 200)]:
        psnr, largest_away, _ = compare_with_render(page, img, path.as_uri(), zoom, ox, oy)
        assert psnr >= 40 and largest_away <= 3, (zoom, psnr, largest_away)


def test_grey_images_and_srgb_transfer(page, tmp_path):
    colour = patch_zoo(seed=7)
    grey = bixels.BixelImage(colour.samples[:, :, 1].copy(), colour.codes.copy())
    path = tmp_path / "grey.html"
    view.export_page(grey, "grey", str(path))
    zoom, ox, oy = 16, 32, 24  # the canvas inside the image
    open_view(page, path.as_uri() + "#" + view_fragment(zoom, ox, oy, CANVAS))
    shot = screenshot(page).astype(float)
    linear = bixels.render(grey, zoom, roi=(ox, oy, ox + CANVAS[0], oy + CANVAS[1]))[:, :, 0]
    v = np.clip(linear, 0, 1)
    srgb = np.where(v <= 0.0031308, 12.92 * v, 1.055 * v ** (1 / 2.4) - 0.055) * 255
    for c in range(3):  # grey on all three
        assert np.abs(shot[:, :, c] - np.round(srgb)).mean() < 0.6
        assert np.percentile(np.abs(shot[:, :, c] - np.round(srgb)), 99) <= 3


def test_split_view_shows_plain_bilinear_on_the_left(page, zoo_page):
    img, url = zoo_page
    zoom, ox, oy = 16, 32, 24  # the canvas inside the image
    open_view(page, url + "#" + view_fragment(zoom, ox, oy, CANVAS, transfer="none", split=1))
    shot = screenshot(page).astype(float)
    roi = (ox, oy, ox + CANVAS[0], oy + CANVAS[1])
    plain = bixels.BixelImage(img.samples.copy())  # the same samples, no boundaries
    half = CANVAS[0] // 2
    want_left = np.round(np.clip(bixels.render(plain, zoom, roi=roi), 0, 1) * 255)[:, :half - 1]
    want_right = np.round(np.clip(bixels.render(img, zoom, roi=roi), 0, 1) * 255)[:, half + 1:]
    assert np.abs(shot[:, :half - 1] - want_left).max() <= 3
    assert (shot[:, half] == 255).all()  # the divider
    assert np.percentile(np.abs(shot[:, half + 1:] - want_right), 99) <= 3
    # The left half really lacks the boundaries: it differs from the bixels' render.
    assert np.abs(shot[:, :half - 1] - np.round(np.clip(bixels.render(img, zoom, roi=roi), 0, 1) * 255)[:, :half - 1]).max() > 40


def state(page) -> dict:
    return page.evaluate("({...bixelsView.state})")


def test_wheel_zooms_about_the_cursor(page, zoo_page):
    img, url = zoo_page
    open_view(page, url + "#" + view_fragment(4, 0, 0, CANVAS))
    for (u, v), delta in [((70, 50), -300), ((250, 190), 200), ((160, 120), -600)]:
        page.mouse.move(u, v)
        before = state(page)
        under_before = page.evaluate(f"bixelsView.samplePoint({u}, {v})")
        page.mouse.wheel(0, delta)
        page.wait_for_function(f"bixelsView.state.zoom !== {before['zoom']}")
        after = state(page)
        assert (after["zoom"] > before["zoom"]) == (delta < 0)
        under_after = page.evaluate(f"bixelsView.samplePoint({u}, {v})")
        # The sample under the cursor stays put to one screen pixel.
        moved = math.hypot(under_after[0] - under_before[0], under_after[1] - under_before[1]) * after["zoom"]
        assert moved <= 1
        wait_drawn(page)
        # The URL holds the new view.
        fragment = dict(p.split("=") for p in page.evaluate("location.hash")[1:].split("&"))
        assert float(fragment["zoom"]) == pytest.approx(after["zoom"], rel=1e-5)


def test_drag_pans_the_picture(page, zoo_page):
    img, url = zoo_page
    open_view(page, url + "#" + view_fragment(16, 32, 24, CANVAS, transfer="none"))
    before = screenshot(page).astype(float)
    start = state(page)
    page.mouse.move(100, 100)
    page.mouse.down()
    page.mouse.move(130, 110, steps=5)
    page.mouse.move(150, 120, steps=5)
    page.mouse.up()
    wait_drawn(page)
    after = screenshot(page).astype(float)
    end = state(page)
    assert end["x"] == pytest.approx(start["x"] - 50 / 16, abs=1e-6)
    assert end["y"] == pytest.approx(start["y"] - 20 / 16, abs=1e-6)
    # The picture moved 50 pixels right and 20 down, unchanged.
    assert np.abs(after[20:, 50:] - before[:-20, :-50]).max() <= 2


def test_pinch_zooms_about_the_fingers(page, zoo_page):
    img, url = zoo_page
    open_view(page, url + "#" + view_fragment(4, 0, 0, CANVAS))
    z0 = state(page)["zoom"]
    mid_before = page.evaluate("bixelsView.samplePoint(160, 120)")
    page.evaluate("""() => {
        const c = document.getElementById('view');
        const ev = (type, id, x, y) => c.dispatchEvent(new PointerEvent(type, {pointerId: id, clientX: x,
            clientY: y, bubbles: true, isPrimary: id === 1, pointerType: 'touch'}));
        ev('pointerdown', 1, 110, 120); ev('pointerdown', 2, 210, 120);
        for (let k = 1; k <= 10; ++k) { ev('pointermove', 1, 110 - 5 * k, 120); ev('pointermove', 2, 210 + 5 * k, 120); }
        ev('pointerup', 1, 60, 120); ev('pointerup', 2, 260, 120);
    }""")
    wait_drawn(page)
    assert state(page)["zoom"] == pytest.approx(2 * z0, rel=1e-6)  # the fingers spread from 100 to 200
    mid_after = page.evaluate("bixelsView.samplePoint(160, 120)")
    assert math.hypot(mid_after[0] - mid_before[0], mid_after[1] - mid_before[1]) * 2 * z0 <= 1


def test_keys_and_the_readout(page, zoo_page):
    img, url = zoo_page
    open_view(page, url + "#" + view_fragment(5.5, 10, 10, CANVAS))
    page.keyboard.press("1")
    wait_drawn(page)
    s = state(page)
    assert s["zoom"] == 1
    # 1:1 puts samples on pixel centres: screen pixel centres show whole sample coordinates.
    centre = page.evaluate("bixelsView.samplePoint(10.5, 20.5)")
    assert centre[0] == pytest.approx(round(centre[0]), abs=1e-9)
    assert centre[1] == pytest.approx(round(centre[1]), abs=1e-9)
    page.keyboard.press("f")
    wait_drawn(page)
    s = state(page)
    assert s["zoom"] == pytest.approx(min(CANVAS[0] / img.width, CANVAS[1] / img.height))
    assert (s["x"], s["y"]) == pytest.approx(((img.width - 1) / 2, (img.height - 1) / 2))
    open_view(page, url + "#x=10&y=8&zoom=5.5")
    page.add_style_tag(content="#hud { display: block !important; }")
    page.mouse.move(200, 60)
    text = page.inner_text("#hud")
    x, y = page.evaluate("bixelsView.samplePoint(200, 60)")
    assert (x, y) == pytest.approx((10 + 40 / 5.5, 8 - 60 / 5.5))
    assert "zoom 5.5x" in text
    assert f"sample ({x:.2f}, {y:.2f})" in text


def test_boundary_toggle_draws_the_boundary_graph(page, zoo_page):
    img, url = zoo_page
    zoom, ox, oy = 16, 32, 24
    fragment = view_fragment(zoom, ox, oy, CANVAS, transfer="none")
    open_view(page, url + "#" + fragment)
    plain = screenshot(page).astype(float)
    page.keyboard.press("b")
    wait_drawn(page)
    assert "boundaries=1" in page.evaluate("location.hash")
    drawn = np.abs(screenshot(page).astype(float) - plain).max(-1) > 24
    # Screen position of sample point p: pixel u covers [u, u + 1) and shows the point
    # (u + 0.5 + ox) / zoom - 0.5 at its centre.
    lines = [(np.asarray(a) + 0.5) * zoom - [ox, oy] for a in bixels.boundaries(img)]
    pieces = []
    for a in lines:
        for p, q in zip(a[:-1], a[1:]):
            n = max(1, int(np.ceil(np.hypot(*(q - p)) * 4)))
            pieces.append(p + np.linspace(0, 1, n + 1)[:, None] * (q - p))
    points = np.concatenate(pieces)
    inside = (points[:, 0] > 2) & (points[:, 0] < CANVAS[0] - 2) & (points[:, 1] > 2) & (points[:, 1] < CANVAS[1] - 2)
    from scipy.spatial import cKDTree
    drawn_centres = np.argwhere(drawn)[:, ::-1] + 0.5
    assert len(drawn_centres) > 500
    # Every drawn pixel lies on a boundary, and every boundary inside the view is drawn.
    d_drawn, _ = cKDTree(points).query(drawn_centres)
    assert d_drawn.max() <= 1.4
    d_line, _ = cKDTree(drawn_centres).query(points[inside])
    assert d_line.max() <= 0.75


def test_the_exported_page_shows_the_served_picture(page, zoo_page, tmp_path):
    img, url = zoo_page
    fragment = view_fragment(8, 40, 30, CANVAS)
    server = view.make_server(img, "zoo")
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        open_view(page, f"http://127.0.0.1:{server.server_address[1]}/#{fragment}")
        served = screenshot(page)
    finally:
        server.shutdown()
        server.server_close()
    open_view(page, url + "#" + fragment)  # the exported page, from file://, no server
    assert np.array_equal(screenshot(page), served)


def test_an_image_beyond_the_texture_limit_is_refused_in_words(page, tmp_path):
    largest = page.evaluate("document.createElement('canvas').getContext('webgl2').getParameter(0x0D33)")
    img = bixels.BixelImage(np.zeros((2, largest + 1), np.float32))
    path = tmp_path / "wide.html"
    view.export_page(img, "wide", str(path))
    page.goto(path.as_uri())
    page.wait_for_function("window.bixelsView && bixelsView.error")
    text = page.inner_text("#message")
    assert f"{largest + 1} x 2 samples" in text and str(largest) in text


def test_a_browser_without_webgl2_is_told_so(playwright, zoo_page):
    img, url = zoo_page
    b = launch(playwright, ("--disable-webgl", "--disable-3d-apis"))
    try:
        pg = b.new_page()
        pg.goto(url)
        pg.wait_for_function("window.bixelsView && bixelsView.error")
        assert "needs WebGL2" in pg.inner_text("#message")
    finally:
        b.close()


def test_high_density_screens_count_device_pixels(browser, zoo_page):
    """At devicePixelRatio 2 the fragment's pixels are device pixels: the same view on a
    canvas of half the CSS size shows the same picture."""
    img, url = zoo_page
    page = browser.new_page(viewport={"width": CANVAS[0] // 2, "height": CANVAS[1] // 2}, device_scale_factor=2)
    try:
        zoom, ox, oy = 8, 40, 30
        psnr, largest_away, pixels = compare_with_render(page, img, url, zoom, ox, oy)
        assert pixels > 10_000 and psnr >= 40 and largest_away <= 3
        # The wheel zooms about the cursor in device pixels too.
        page.mouse.move(40, 30)
        under = page.evaluate("bixelsView.samplePoint(80, 60)")
        page.mouse.wheel(0, -300)
        page.wait_for_function(f"bixelsView.state.zoom > {zoom}")
        after = page.evaluate("bixelsView.samplePoint(80, 60)")
        assert math.hypot(after[0] - under[0], after[1] - under[1]) * state(page)["zoom"] <= 1
    finally:
        page.close()
