"""Boundary input that must be refused clearly, or read in bounded time: SVG files that are
empty, not SVG, hostile XML, non-finite or huge, enormous or deeply nested; label maps and
masks of odd shapes, types and memory layouts. (test_rasterize.py and test_labels.py hold
the common mistakes; this file holds the hostile and extreme ones.)"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import bixels

SVG = '<svg xmlns="http://www.w3.org/2000/svg" width="8" height="8">\n{}\n</svg>\n'


def refused(path, *words):
    with pytest.raises(bixels.BixelsError) as e:
        bixels.rasterize(path, 8, 8)
    message = str(e.value)
    assert str(path) in message, message
    for w in words:
        assert w in message, message
    return message


# -- SVG ------------------------------------------------------------------------------------

@pytest.mark.parametrize("text, words", [
    ("", ["malformed SVG", "Document is empty"]),  # the XML parser's (libxml2's) own words
    ("  \n\t\n", ["malformed SVG"]),
    ("<html><path d='M 1 1 L 3 3'/></html>", ["not an SVG document"]),
    (SVG.format(""), ["no boundaries found"]),
])
def test_empty_and_foreign_documents(tmp_path, text, words):
    (tmp_path / "e.svg").write_text(text)
    refused(tmp_path / "e.svg", *words)


@pytest.mark.parametrize("body, words", [
    ('<path d="M NaN 1 L 3 3"/>', ["line 2: <path>", "path data"]),
    ('<line x1="nan" y1="1" x2="3" y2="3"/>', ["<line>", "x1='nan'"]),
    ('<polyline points="1,1 nan,3"/>', ["<polyline>", "not all numbers"]),
    ('<circle cx="inf" cy="3" r="1"/>', ["<circle>", "cx='inf'"]),
    ('<g transform="scale(1e200)"><path d="M 1 1 L 2 3" transform="scale(1e200)"/></g>',
     ["<path>", "not finite"]),
])
def test_non_finite_coordinates_name_the_element(tmp_path, body, words):
    (tmp_path / "n.svg").write_text(SVG.format(body))
    refused(tmp_path / "n.svg", *words)


@pytest.mark.parametrize("body", ['<path id="far" d="M 1 1 L 1e20 3"/>',
                                  '<g transform="scale(1e300)"><path id="far" d="M 1 1 L 2 3"/></g>'])
def test_huge_finite_coordinates_name_the_file_and_element(tmp_path, body):
    (tmp_path / "h.svg").write_text(SVG.format(body))
    refused(tmp_path / "h.svg", "<path id='far'>", "1e12")


def test_a_viewbox_that_is_not_four_numbers_is_refused(tmp_path):
    (tmp_path / "v.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 nan 8">'
                                    '<path d="M 1 1 L 3 3"/></svg>')
    refused(tmp_path / "v.svg", "viewBox")


def test_entity_expansion_bombs_are_refused(tmp_path):
    entities = '<!ENTITY a "aaaaaaaaaa">' + "".join(
        f'<!ENTITY {n} "{("&" + p + ";") * 10}">' for p, n in zip("abcdefg", "bcdefgh"))
    (tmp_path / "bomb.svg").write_text(f'<?xml version="1.0"?><!DOCTYPE svg [{entities}]>'
                                       + SVG.format('<desc>&h;</desc><path d="M 1 1 L 3 3"/>'))
    refused(tmp_path / "bomb.svg", "malformed SVG")


def test_external_entities_are_not_read(tmp_path):
    (tmp_path / "secret.txt").write_text("M 1 1 L 3 3")
    (tmp_path / "x.svg").write_text(
        f'<?xml version="1.0"?><!DOCTYPE svg [<!ENTITY x SYSTEM "file://{tmp_path}/secret.txt">]>'
        + SVG.format('<path d="&x;"/>'))
    refused(tmp_path / "x.svg", "entity")


def nested_groups(depth: int) -> str:
    return SVG.format("<g>" * depth + '<path d="M 1 1 L 3 3"/>' + "</g>" * depth)


def test_deeply_nested_groups_are_refused_clearly(tmp_path):
    (tmp_path / "deep.svg").write_text(nested_groups(10_000))
    message = refused(tmp_path / "deep.svg", "nested")
    assert "recursion" not in message


def test_moderately_nested_groups_are_read(tmp_path):
    (tmp_path / "nested.svg").write_text(nested_groups(100))
    assert bixels.rasterize(tmp_path / "nested.svg", 8, 8).report.tiles_used > 0


ENORMOUS = {
    "a path of 10^6 commands": lambda: '<path d="M 0.5 0.5' + " L 7.5 7.3 L 0.5 0.6" * 500_000 + '"/>',
    "10^5 paths": lambda: '<path d="M 0.5 0.5 L 7.5 7.5"/>\n' * 100_000,
    "a circle flattening to 10^8 points": lambda: '<circle cx="4" cy="4" r="1e12"/>',
}


@pytest.mark.parametrize("what", ENORMOUS)
def test_enormous_drawings_finish_in_bounded_time_or_are_refused(tmp_path, what):
    (tmp_path / "big.svg").write_text(SVG.format(ENORMOUS[what]()))
    script = textwrap.dedent(f"""
        import bixels
        try:
            bixels.rasterize({str(tmp_path / "big.svg")!r}, 8, 8)
            print("read")
        except bixels.BixelsError as e:
            print("refused:", e)
    """)
    start = time.monotonic()
    try:
        out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=30)
    except subprocess.TimeoutExpired:
        pytest.fail(f"{what}: neither read nor refused within 30 s")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "read\n" or ("refused:" in out.stdout and "big.svg" in out.stdout), out.stdout
    assert time.monotonic() - start < 30


# -- label maps and masks ------------------------------------------------------------------

def labels():
    m = np.zeros((6, 8), np.int32)
    m[:, 4:] = 1
    m[2:4, 1:3] = 2
    return m


@pytest.mark.parametrize("layout", [
    lambda m: m.tolist(), lambda m: m.astype(">i4"), lambda m: np.asfortranarray(m),
    lambda m: np.repeat(m, 2, axis=1)[:, ::2], lambda m: (-m).astype(np.int8),
    lambda m: m.astype(np.uint64) + np.uint64(2**63),  # beyond int64: still distinct labels
])
def test_any_integer_layout_of_a_label_map_gives_the_same_codes(layout):
    np.testing.assert_array_equal(bixels.codes_from_labels(layout(labels())).codes,
                                  bixels.codes_from_labels(labels()).codes)


@pytest.mark.parametrize("bad, message", [
    (np.zeros((0, 0), np.int32), "0 x 0 pixels .* fewer than 2 x 2"),
    (np.zeros((1, 5), np.int32), "5 x 1 pixels .* fewer than 2 x 2"),
    (np.int32(3), r"2-D array \(rows, columns\), got shape \(\)"),
    ([[1, 2], [3]], "array-like"),
    (np.array([["a", "b"], ["c", "d"]]), "must hold integers, got dtype <U1"),
    (np.array([[1, None], [2, 3]], object), "must hold integers, got dtype object"),
    (np.zeros((4, 4), complex), "must hold integers, got dtype complex128"),
])
def test_label_maps_of_odd_shapes_and_types_are_refused(bad, message):
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.codes_from_labels(bad)


@pytest.mark.parametrize("bad, message", [
    (np.where(labels() > 0, np.inf, 0.0), "row 0, column 4 is not a finite number"),
    (np.zeros((0, 3)), "fewer than 2 x 2"),
    (np.zeros((4, 4), complex), "must hold real numbers"),
])
def test_masks_of_odd_values_shapes_and_types_are_refused(bad, message):
    with pytest.raises(bixels.BixelsError, match=message):
        bixels.codes_from_mask(bad)


def test_make_with_a_label_map_of_the_wrong_type_names_it():
    with pytest.raises(bixels.BixelsError, match="label map must hold integers"):
        bixels.make(np.zeros((6, 8), np.float32), labels=labels().astype(float))


def test_a_path_that_is_not_utf8_is_named_escaped(tmp_path):
    # os.fsencode gives the byte 0xff back: the message must still reach Python.
    path = str(tmp_path) + "/\udcffmissing.bxl"
    with pytest.raises(bixels.BixelsFileError, match=r"\\xffmissing\.bxl"):
        bixels.read(path)
