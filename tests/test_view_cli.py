"""bixels view on the command line: the server it starts (the page and data it serves, the
picture a real browser draws from them, a clean stop on Ctrl-C), --export, and bad input:
one clear error line and nothing left running."""

from __future__ import annotations

import base64
import json
import os
import re
import signal
import socket
import subprocess
import struct
import sys
import urllib.request
import zlib
from pathlib import Path

import numpy as np
import pytest
from playwright.sync_api import sync_playwright

import bixels
from support.browser import launch, open_view, screenshot, view_fragment

ENV = {**os.environ, "PYTHONPATH": os.pathsep.join(
    filter(None, [str(Path(bixels.__file__).parents[1]), os.environ.get("PYTHONPATH")]))}
# 1:1 on a 160 x 120 canvas, the 16 x 12 samples on the pixels [72, 88) x [54, 66).
ONE_TO_ONE = view_fragment(1, -72, -54, (160, 120), transfer="none")
ADDRESS = re.compile(r"at (http://127\.0\.0\.1:(\d+)/) \(Ctrl-C stops\)$")


@pytest.fixture
def bxl(tmp_path: Path) -> Path:
    rng = np.random.default_rng(11)
    codes = rng.integers(0, 256, (12, 16)).astype(np.uint8)
    img = bixels.BixelImage(rng.random((12, 16, 3)).astype(np.float32), codes)
    path = tmp_path / "random.bxl"
    bixels.write(path, img)
    return path


def start(*args: str, preexec_fn=None) -> tuple[subprocess.Popen, str, int]:
    """bixels view ... --no-browser, and the address and port it printed."""
    proc = subprocess.Popen([sys.executable, "-m", "bixels", "view", *args, "--no-browser"], env=ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=preexec_fn)
    line = proc.stdout.readline()
    found = ADDRESS.search(line)
    if not found:
        proc.kill()
        raise AssertionError(f"no address in {line!r}; stderr: {proc.stderr.read()}")
    return proc, found.group(1), int(found.group(2))


def stop(proc: subprocess.Popen, number: int = signal.SIGINT) -> tuple[int, str, str]:
    proc.send_signal(number)
    out, err = proc.communicate(timeout=30)
    return proc.returncode, out, err


def view_command(*args: str) -> subprocess.CompletedProcess:
    """bixels view ... run to its end."""
    return subprocess.run([sys.executable, "-m", "bixels", "view", *args], env=ENV, capture_output=True,
                          text=True, timeout=60)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_the_server_serves_a_page_a_browser_draws_and_stops_on_ctrl_c(bxl):
    proc, url, port = start(str(bxl))
    try:
        page = urllib.request.urlopen(url, timeout=30).read().decode()
        assert "<canvas" in page and "bixels-shader" in page and "random.bxl" in page
        data = urllib.request.urlopen(url + "data.bin", timeout=30).read()
        assert len(data) > 16 * 12 * 3 * 4  # the samples at least
        with pytest.raises(urllib.error.HTTPError) as missing:
            urllib.request.urlopen(url + "nothing-here", timeout=30)
        assert missing.value.code == 404
        with sync_playwright() as p:
            browser = launch(p)
            try:
                pg = browser.new_page(viewport={"width": 160, "height": 120})
                # 1:1: the page shows the area display at scale 1, as bixels.render does.
                open_view(pg, url + "#" + ONE_TO_ONE)
                shot = screenshot(pg)[54:66, 72:88].astype(float)
            finally:
                browser.close()
        want = np.round(np.clip(bixels.render(bixels.read(bxl)), 0, 1) * 255)
        assert np.percentile(np.abs(shot - want), 95) <= 1
    finally:
        code, out, err = stop(proc)
    assert code == 0, err
    assert "stopped" in out and err == ""
    with pytest.raises(OSError):  # nothing listens any more
        socket.create_connection(("127.0.0.1", port), timeout=5)


@pytest.mark.parametrize("number", [signal.SIGINT, signal.SIGTERM])
def test_the_server_stops_cleanly_on_a_signal_even_started_as_a_background_job(bxl, number):
    # A shell starts `bixels view ... &` with SIGINT ignored; the viewer still stops on it.
    proc, url, port = start(str(bxl), preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    assert urllib.request.urlopen(url, timeout=30).status == 200
    code, out, err = stop(proc, number)
    assert code == 0, err
    assert "stopped" in out and err == ""
    with pytest.raises(OSError):
        socket.create_connection(("127.0.0.1", port), timeout=5)


def test_port_chooses_the_port_and_a_taken_one_is_one_error_line(bxl):
    port = free_port()
    proc, url, printed = start(str(bxl), "--port", str(port))
    try:
        assert printed == port
        second = view_command(str(bxl), "--port", str(port), "--no-browser")
        assert second.returncode == 1
        assert second.stdout == ""
        assert second.stderr.count("\n") == 1
        assert second.stderr == (f"bixels: error: port {port} on 127.0.0.1 is in use: choose another "
                                 "with --port, or leave it out for a free one\n")
    finally:
        stop(proc)


@pytest.mark.parametrize("make_input, problem", [
    (lambda d: d / "missing.bxl", "missing.bxl"),
    (lambda d: bixels.write_pixels(d / "photo.png", np.zeros((4, 4, 3))) or d / "photo.png", "photo.png"),
    (lambda d: (d / "text.bxl").write_text("not a bixel file") and d / "text.bxl", "text.bxl"),
])
def test_bad_input_is_one_error_line_and_nothing_runs(tmp_path, make_input, problem):
    path = make_input(tmp_path)
    done = view_command(str(path), "--no-browser")
    assert done.returncode == 1
    assert done.stdout == ""  # no address: no server was started
    assert done.stderr.startswith("bixels: error: ") and done.stderr.count("\n") == 1
    assert problem in done.stderr


def test_a_port_out_of_range_is_refused(bxl):
    done = view_command(str(bxl), "--port", "70000")
    assert done.returncode == 2
    assert "a port must be a whole number from 0 to 65535, got '70000'" in done.stderr


@pytest.mark.parametrize("half", [False, True])
def test_export_writes_one_self_contained_page(bxl, tmp_path, half):
    if half:  # HALF samples travel as half floats, exactly
        bixels.write(bxl, bixels.read(bxl), half=True)
    out = tmp_path / "page.html"
    done = view_command(str(bxl), "--export", str(out))
    assert done.returncode == 0, done.stderr
    text = out.read_text()
    assert 'id="bixels-data"' in text
    packed = text.split('id="bixels-data" type="application/octet-stream">')[1].split("<")[0]
    data = zlib.decompress(base64.b64decode(packed))
    header = json.loads(data[4:4 + struct.unpack("<I", data[:4])[0]])
    assert header["sample_type"] == ("half" if half else "float")
    assert "data.bin" not in text.split('id="bixels-data"')[0]  # it fetches nothing when data is embedded
    with sync_playwright() as p:
        browser = launch(p)
        try:
            pg = browser.new_page(viewport={"width": 160, "height": 120})
            # No network at all: everything the page needs is in it.
            pg.route("**/*", lambda route: route.abort() if not route.request.url.startswith("file:") else route.continue_())
            open_view(pg, out.as_uri() + "#" + ONE_TO_ONE)
            shot = screenshot(pg)[54:66, 72:88].astype(float)
        finally:
            browser.close()
    want = np.round(np.clip(bixels.render(bixels.read(bxl)), 0, 1) * 255)
    assert np.percentile(np.abs(shot - want), 95) <= 1


def test_export_refuses_other_extensions_and_a_failed_export_keeps_the_old_page(bxl, tmp_path):
    out = tmp_path / "page.png"
    done = view_command(str(bxl), "--export", str(out))
    assert done.returncode == 1
    assert "view writes a web page: output" in done.stderr and ".html" in done.stderr
    assert not out.exists()
    old = tmp_path / "page.html"
    old.write_text("the old page")
    broken = tmp_path / "broken.bxl"
    broken.write_bytes(bxl.read_bytes()[:200])  # truncated: the export fails reading it
    done = view_command(str(broken), "--export", str(old))
    assert done.returncode == 1 and "broken.bxl" in done.stderr
    assert old.read_text() == "the old page"
