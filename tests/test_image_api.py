"""The BixelImage contract: constructors, properties, errors, batch evaluation."""

import numpy as np
import pytest

import bixels


def test_defaults_and_properties():
    s = np.arange(24, dtype=np.float32).reshape(2, 4, 3)
    img = bixels.BixelImage(s)
    assert (img.width, img.height, img.channels) == (4, 2, 3)
    assert img.samples.shape == (2, 4, 3) and img.samples.dtype == np.float32
    np.testing.assert_array_equal(img.samples, s)
    assert img.codes.dtype == np.uint8 and (img.codes == 0xC0).all()
    assert img.channel_names == ["R", "G", "B"]
    assert not img.has_boundaries()
    assert "4x2" in repr(img)


def test_two_dimensional_samples_have_one_channel():
    img = bixels.BixelImage(np.ones((3, 5)))
    assert img.samples.shape == (3, 5, 1)
    assert img.channel_names == ["Y"]


def test_samples_view_keeps_image_alive_and_writes_through():
    img = bixels.BixelImage(np.zeros((2, 2), np.float32))
    view = img.samples
    view[0, 0, 0] = 4.0
    assert img.evaluate([[0, 0]])[0, 0] == 4.0
    del img
    assert view[0, 0, 0] == 4.0


def test_float64_and_integer_samples_convert():
    img = bixels.BixelImage(np.array([[0, 255], [128, 64]], np.uint8))
    assert img.samples.dtype == np.float32
    assert img.evaluate([[0.5, 0.5]])[0, 0] == pytest.approx((0 + 255 + 128 + 64) / 4)


@pytest.mark.parametrize("samples, message", [
    (np.zeros(5), "shape"),
    (np.zeros((2, 2, 2, 2)), "shape"),
    (np.array([["a", "b"], ["c", "d"]]), "dtype"),
    (np.zeros((2, 2), complex), "dtype"),
    (np.zeros((0, 3)), "empty"),
    (np.zeros((2, 2, 0)), "channel"),
])
def test_bad_samples_raise_value_error(samples, message):
    with pytest.raises(ValueError, match=message):
        bixels.BixelImage(samples)


@pytest.mark.parametrize("codes, message", [
    (np.zeros((2, 3), np.uint8), r"shape \(3, 2\)"),
    (np.zeros((3, 2), np.float32), "integer"),
    (np.full((3, 2), 256), "0-255"),
    (np.full((3, 2), -1), "0-255"),
])
def test_bad_codes_raise_value_error(codes, message):
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.BixelImage(np.zeros((3, 2)), codes)


def test_channel_names_must_match_channels():
    with pytest.raises(ValueError, match="2 channel names"):
        bixels.BixelImage(np.zeros((2, 2, 3)), channel_names=["X", "Y"])
    img = bixels.BixelImage(np.zeros((2, 2, 2)), channel_names=["Z", "depth"])
    assert img.channel_names == ["Z", "depth"]


def test_errors_are_value_errors():
    assert issubclass(bixels.BixelsError, ValueError)
    assert issubclass(bixels.BixelsFileError, bixels.BixelsError)
    assert issubclass(bixels.BixelsFileError, OSError)


def test_points_shapes():
    img = bixels.BixelImage(np.random.default_rng(0).random((4, 4, 2)))
    assert img.evaluate(np.zeros((7, 2))).shape == (7, 2)
    assert img.evaluate(np.zeros((3, 5, 2))).shape == (3, 5, 2)
    assert img.evaluate([0.5, 0.5]).shape == (2,)
    assert img.evaluate(np.zeros((0, 2))).shape == (0, 2)
    with pytest.raises(ValueError, match=r"\(N, 2\)"):
        img.evaluate(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="real numbers"):
        img.evaluate(np.array([["a", "b"]]))


def test_outside_points_clamp_to_edge_and_nan_gives_nan():
    s = np.array([[0, 1], [2, 3]], np.float32)
    img = bixels.BixelImage(s)
    np.testing.assert_allclose(img.evaluate([[-5, -5], [9, 0.5], [np.inf, -np.inf]])[:, 0],
                               [0, 2, 1])
    assert np.isnan(img.evaluate([[np.nan, 0]])).all()


def test_threads_give_identical_results():
    rng = np.random.default_rng(5)
    img = bixels.BixelImage(rng.random((64, 64, 3), np.float32),
                            rng.integers(0, 256, (64, 64)).astype(np.uint8))
    points = rng.uniform(0, 63, (100_000, 2))
    one = img.evaluate(points, threads=1)
    np.testing.assert_array_equal(one, img.evaluate(points, threads=0))
    np.testing.assert_array_equal(one, img.evaluate(points, threads=3))


def test_copy_is_deep():
    img = bixels.BixelImage(np.zeros((2, 2)))
    other = img.copy()
    other.samples[0, 0, 0] = 1
    assert img.samples[0, 0, 0] == 0


def test_canonicalize_codes_keeps_values():
    rng = np.random.default_rng(9)
    s = rng.random((5, 6, 1), np.float32)
    img = bixels.BixelImage(s, rng.integers(0, 256, (5, 6)).astype(np.uint8))
    points = rng.uniform(0, 5, (500, 2)) * [1, 0.8]
    before = img.evaluate(points)
    img.canonicalize_codes()
    assert (img.codes[-1] & 0x80).all() and (img.codes[:, -1] & 0x40).all()
    assert (img.codes[-1] & 0x3F == 0).all() and (img.codes[:, -1] & 0x3F == 0).all()
    np.testing.assert_array_equal(img.evaluate(points), before)


def test_code_fields_round_trip():
    rng = np.random.default_rng(2)
    codes = rng.integers(0, 256, (4, 5)).astype(np.uint8)
    f = bixels.decode_codes(codes)
    np.testing.assert_array_equal(bixels.encode_codes(f["v_intact"], f["h_intact"], f["i"], f["j"]), codes)
    assert bixels.decode_codes([0xC0 | (7 << 3) | 2])["xp"][0] == 7.5 / 8
    assert bixels.decode_codes([0xC0 | (7 << 3) | 2])["yp"][0] == 2.5 / 8
