"""bixels view: an interactive deep-zoom viewer in the browser.

The page (``data/view/``) reconstructs the bixel image on the GPU with WebGL2: the samples
and the C++ core's region tables (``_core.view_tables``: every boundary tile's residue
polynomials, made by the patch code render uses) are uploaded once as textures and one
fragment shader draws the display (spec section 6) of every screen pixel.

``serve`` runs a local HTTP server for one file; ``export_page`` writes one self-contained
HTML file with the data embedded.
"""

from __future__ import annotations

import base64
import errno
import html
import http.server
import json
import re
import signal
import struct
import sys
import threading
import webbrowser
import zlib
from importlib import resources
from typing import Callable, Optional

import numpy as np

from . import _core

PAGE_FILES = resources.files(__package__) / "data" / "view"


def shown_channels(img: _core.BixelImage) -> int:
    """The channels the page shows: the first three as RGB, else the first as grey."""
    return 3 if img.channels >= 3 else 1


def view_data(img: _core.BixelImage, name: str = "", half: bool = False) -> bytes:
    """The page's data: a little-endian uint32 header length, a JSON header, then the samples
    (H, W, shown channels; float32, or float16 with half, which holds a HALF file's values
    exactly in half the memory), int32 tile records (H-1, W-1) and float32 records, each at
    the byte offset the header gives, counted from the header's end (4-byte aligned)."""
    channels = shown_channels(img)
    tiles, records = _core.view_tables(img, channels)
    samples = np.ascontiguousarray(img.samples[:, :, :channels], dtype=np.float16 if half else np.float32)
    header = {
        "name": name,
        "width": img.width,
        "height": img.height,
        "channels": channels,
        "sample_type": "half" if half else "float",
        "channel_names": list(img.channel_names),
        "model": img.model,
        "point_bits": img.point_bits,
        "supersample": _core.DEFAULTS["render"]["supersample"],
        "filter": _core.DEFAULTS["render"]["filter"],  # the page draws the box filter
        "header_texels": _core.VIEW_HEADER_TEXELS,
        "max_regions": _core.VIEW_MAX_REGIONS,
        "texels_per_record": records.shape[1],
        "record_count": records.shape[0],
        "tiles_x": tiles.shape[1],
        "tiles_y": tiles.shape[0],
    }
    arrays = {"samples": samples, "tiles": tiles, "records": records}
    offsets, offset, parts = {}, 0, []
    for key, a in arrays.items():
        offsets[key] = offset
        parts.append(a.tobytes() + b"\0" * (-a.nbytes % 4))  # each array 4-byte aligned
        offset += len(parts[-1])
    text = json.dumps({**header, "offsets": offsets}).encode()
    text += b" " * (-(4 + len(text)) % 4)
    return b"".join([struct.pack("<I", len(text)), text] + parts)


def page_html(title: str, data: Optional[bytes] = None) -> str:
    """The viewer page; with data, the data embedded (deflated, base64), so that the page
    needs no server; without, the page fetches data.bin beside it."""
    page = (PAGE_FILES / "page.html").read_text(encoding="utf-8")
    embedded = ""
    if data is not None:
        packed = base64.b64encode(zlib.compress(data, 6)).decode("ascii")
        embedded = f'<script id="bixels-data" type="application/octet-stream">{packed}</script>'
    replacements = {
        "TITLE": html.escape(title),
        "SHADER": (PAGE_FILES / "display.frag").read_text(encoding="utf-8"),
        "SCRIPT": (PAGE_FILES / "view.js").read_text(encoding="utf-8"),
        "DATA": embedded,
    }
    # One pass, so that a title holding "{{DATA}}" stays text.
    return re.sub(r"\{\{(TITLE|SHADER|SCRIPT|DATA)\}\}", lambda m: replacements[m.group(1)], page)


def export_page(img: _core.BixelImage, name: str, output: str, half: bool = False) -> None:
    """Writes one self-contained HTML page showing img to output (atomically)."""
    text = page_html(name, view_data(img, name, half)).encode("utf-8")

    def write(tmp: str) -> None:
        with open(tmp, "wb") as f:
            f.write(text)

    _core.atomic_write(output, write, "page")


class _Handler(http.server.BaseHTTPRequestHandler):
    routes: dict = {}

    def do_GET(self) -> None:  # noqa: N802 (http.server's name)
        path = self.path.split("?", 1)[0].split("#", 1)[0]
        found = self.routes.get(path)
        if found is None:
            self.send_error(404)
            return
        kind, body = found
        self.send_response(200)
        self.send_header("Content-Type", kind)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("Cache-Control", "no-store")
        self.end_headers()
        try:
            self.wfile.write(body)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the browser went away (a reload during a large image): nothing to say

    def log_message(self, *args) -> None:  # quiet: the terminal shows the address only
        pass


def make_server(img: _core.BixelImage, name: str, port: int = 0, half: bool = False) -> http.server.ThreadingHTTPServer:
    """An HTTP server on 127.0.0.1:port (0: a free port) serving the page at / and the data
    at /data.bin. Raises OSError naming the port when it cannot listen there (taken, say)."""
    routes = {
        "/": ("text/html; charset=utf-8", page_html(name).encode("utf-8")),
        "/data.bin": ("application/octet-stream", view_data(img, name, half)),
    }
    handler = type("Handler", (_Handler,), {"routes": routes})
    try:
        server = http.server.ThreadingHTTPServer(("127.0.0.1", port), handler)
    except OSError as e:
        if e.errno == errno.EADDRINUSE:
            raise OSError(f"port {port} on 127.0.0.1 is in use: choose another with --port, "
                          "or leave it out for a free one") from None
        raise OSError(f"cannot listen on 127.0.0.1:{port}: {e.strerror or e}") from None
    server.daemon_threads = True
    return server


def serve(img: _core.BixelImage, name: str, port: int = 0, open_browser: bool = True, half: bool = False,
          say: Callable[[str], None] = print) -> None:
    """Serves the viewer for img until interrupted (Ctrl-C, SIGINT or SIGTERM), then stops the
    server cleanly."""
    server = make_server(img, name, port, half)
    url = f"http://127.0.0.1:{server.server_address[1]}/"
    stops = _stop_on_signals()
    try:
        say(f"bixels view: {name} at {url} (Ctrl-C stops)")
        sys.stdout.flush()
        if open_browser:
            threading.Thread(target=webbrowser.open, args=(url,), daemon=True).start()
        server.serve_forever()
    except KeyboardInterrupt:
        say("bixels view: stopped")
    finally:
        server.server_close()
        for number, handler in stops.items():
            signal.signal(number, handler)


def _stop_on_signals() -> dict:
    """Makes SIGINT and SIGTERM raise KeyboardInterrupt while the server runs, and returns the
    handlers they had. A shell starts a background job with SIGINT ignored (and Python keeps
    it so), which would leave `bixels view ... &` deaf to the Ctrl-C its banner promises."""
    if threading.current_thread() is not threading.main_thread():
        return {}  # signals reach the main thread only: the caller stops the server there

    def interrupt(number, frame):
        raise KeyboardInterrupt

    return {number: signal.signal(number, interrupt) for number in (signal.SIGINT, signal.SIGTERM)}


__all__ = ["export_page", "make_server", "page_html", "serve", "view_data"]
