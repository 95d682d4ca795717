"""bixels.quality: PSNR and SSIM against closed forms, the edge band against hand-derived
pixel sets, and the baseline enlargements' pixel-centre convention."""

import math

import numpy as np
import pytest

import bixels
from bixels import quality


def test_psnr_of_identical_images_is_infinite():
    img = np.random.default_rng(1).random((9, 7, 3))
    assert quality.psnr(img, img.copy()) == math.inf


@pytest.mark.parametrize("sigma, peak", [(0.05, 1.0), (0.1, 1.0), (0.1, 2.0)])
def test_psnr_of_a_known_noise_level_is_the_analytic_value(sigma, peak):
    rng = np.random.default_rng(2)
    truth = rng.random((32, 40, 3))
    noisy = truth + sigma * rng.choice([-1.0, 1.0], truth.shape)  # MSE exactly sigma^2
    assert quality.psnr(noisy, truth, peak=peak) == pytest.approx(20 * math.log10(peak / sigma), abs=1e-9)


def test_psnr_over_a_mask_counts_only_its_pixels():
    truth = np.zeros((10, 10, 3))
    noisy = truth.copy()
    noisy[:, :5] += 0.1  # error on the left half only
    left = np.zeros((10, 10), bool)
    left[:, :5] = True
    assert quality.psnr(noisy, truth, left) == pytest.approx(20.0)
    assert quality.psnr(noisy, truth, ~left) == math.inf
    assert quality.psnr(noisy, truth) == pytest.approx(20.0 + 10 * math.log10(2))


def test_edge_band_of_a_vertical_line_is_its_column_band():
    # Line x = 10.3 at scale 4: output column u has its centre at (u + 0.5)/4 - 0.5, which lies
    # |u - 42.7| output pixels from the line: within 2 for u = 41..44.
    line = [np.array([[10.3, -10.0], [10.3, 30.0]])]
    band = quality.edge_band(line, (64, 96), 4)
    expected = np.zeros((64, 96), bool)
    expected[:, 41:45] = True
    assert np.array_equal(band, expected)


def test_edge_band_round_a_short_segment_is_a_stadium():
    scale, radius = 3.0, 2.0
    a, b = np.array([4.1, 5.2]), np.array([5.3, 5.9])  # sample coordinates
    band = quality.edge_band([np.stack([a, b])], (40, 40), scale, radius)
    # Brute force: distance from each output pixel centre to the segment, in output pixels.
    v, u = np.mgrid[0:40, 0:40]
    p = np.stack([(u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5], -1)
    t = np.clip(((p - a) @ (b - a)) / ((b - a) @ (b - a)), 0, 1)
    dist = np.hypot(*np.moveaxis(p - (a + t[..., None] * (b - a)), -1, 0)) * scale
    assert np.array_equal(band, dist <= radius)
    assert band.sum() > 20


def test_ssim_of_constant_images_is_the_luminance_term_and_of_equal_ones_1():
    a, b = 0.3, 0.6
    c1 = 0.01 ** 2  # (K1 * data range)^2; with no variance the structure term is 1
    got = quality.ssim(np.full((16, 16, 3), a), np.full((16, 16, 3), b))
    assert got == pytest.approx((2 * a * b + c1) / (a * a + b * b + c1), rel=1e-9)
    noise = np.random.default_rng(3).random((16, 16, 3))
    assert quality.ssim(noise, noise) == pytest.approx(1.0)


@pytest.mark.parametrize("method", quality.BASELINES)
def test_baselines_at_scale_1_return_the_input(method):
    pixels = np.random.default_rng(5).random((11, 13, 3)).astype(np.float32)
    out = quality.enlarge(pixels, 1, method)
    assert out.shape == pixels.shape and out.dtype == np.float32
    assert np.abs(out - pixels).max() < 1e-6


@pytest.mark.parametrize("method, tol", [("bilinear", 1e-5), ("bicubic", 1e-5), ("lanczos", 2e-3)])
@pytest.mark.parametrize("scale", [4, 2.5])
def test_baselines_place_output_pixel_centres_by_the_spec(method, tol, scale):
    # A ramp value = x + 2 y is reproduced by each filter away from the edges, so each output
    # pixel shows the ramp at its centre ((u + 0.5)/s - 0.5, (v + 0.5)/s - 0.5).
    y, x = np.mgrid[0:20, 0:24].astype(np.float32)
    ramp = np.stack([x + 2 * y] * 3, -1)
    out = quality.enlarge(ramp, scale, method)
    oh, ow = out.shape[:2]
    assert (oh, ow) == (math.floor(20 * scale + 0.5), math.floor(24 * scale + 0.5))
    v, u = np.mgrid[0:oh, 0:ow]
    cx, cy = (u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5
    interior = (cx > 3) & (cx < 20) & (cy > 3) & (cy < 16)
    assert np.abs(out[..., 0] - (cx + 2 * cy))[interior].max() < tol * 60


@pytest.mark.parametrize("scale", [3, 3.7])
def test_bilinear_baseline_is_bixels_render_without_boundaries(scale):
    pixels = np.random.default_rng(6).random((9, 12, 3)).astype(np.float32)
    plain = bixels.BixelImage(pixels, np.full((9, 12), 0xC0, np.uint8), model="paper")
    assert np.abs(quality.enlarge(pixels, scale, "bilinear") - bixels.render(plain, scale)).max() < 1e-5


def test_unknown_baseline_names_the_baselines():
    with pytest.raises(ValueError, match="bilinear, bicubic, lanczos"):
        quality.enlarge(np.zeros((2, 2, 1), np.float32), 2, "nearest")
