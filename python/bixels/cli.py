"""The ``bixels`` command: every operation of the package on files.

Each subcommand reads its inputs, calls the library and writes its outputs atomically
(a temporary file renamed into place). Errors print one line naming the file and the
problem and exit with status 1; ``--debug`` shows the traceback instead.
"""

from __future__ import annotations

import argparse
import inspect
import sys
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

import bixels

# Outputs larger than this many pixels are rendered and written strip by strip.
STRIP_THRESHOLD = 16_000_000
STREAMED_FORMATS = (".tif", ".tiff")

# What each command writes to -o, and the extensions that say so (one list of pixel
# formats, pixels.EXTENSIONS). Checked before any work, as is that no input is the output.
BIXEL_EXTENSIONS = (".bxl",)
OUTPUTS = {
    "make": ("bixels", BIXEL_EXTENSIONS),
    "render": ("pixels", bixels.pixels.EXTENSIONS),
    "resize": ("bixels", BIXEL_EXTENSIONS),
    "warp": ("pixels or bixels", bixels.pixels.EXTENSIONS + BIXEL_EXTENSIONS),
    "boundaries": ("SVG", (".svg",)),
    "overlay": ("PNG", (".png",)),
    "view": ("a web page", (".html", ".htm")),  # with --export
}
INPUTS = ("input", "pixels", "boundaries", "labels", "mask", "field")  # the argument names of input files

# The library's defaults and names (spec section 6), from the C++ options structs.
RENDER_DEFAULTS = bixels._core.DEFAULTS["render"]
MAKE_DEFAULTS = bixels._core.DEFAULTS["make"]
DETECT_DEFAULTS = bixels._core.DEFAULTS["detect"]
REFINE_DEFAULTS = bixels._core.DEFAULTS["refine"]
FILTERS = list(bixels._core.FILTERS)
MODELS = list(bixels._core.DISPLAY_MODELS)


def display_arguments(p: argparse.ArgumentParser, supersample_help: str) -> None:
    """The display options of render and warp, with the library's defaults."""
    p.add_argument("--supersample", type=int, default=RENDER_DEFAULTS["supersample"],
                   help=f"{supersample_help} (default {RENDER_DEFAULTS['supersample']})")
    p.add_argument("--filter", choices=FILTERS, default=RENDER_DEFAULTS["filter"],
                   help=f"box (the pixel's footprint) or tent (default: {RENDER_DEFAULTS['filter']})")
    p.add_argument("--model", choices=MODELS, default=None,
                   help="area (the bixel image averaged over each pixel) or paper (the paper's "
                        "display) (default: the file's bixel:model)")


def work_and_output_arguments(p: argparse.ArgumentParser, outputs: str, pixels: bool) -> None:
    """--depth (for pixel outputs), --threads and -o of render, resize and warp."""
    if pixels:
        p.add_argument("--depth", choices=["uint8", "uint16", "float", "half"], default=None,
                       help="stored pixel type (default: the format's usual one)")
    p.add_argument("--threads", type=int, default=RENDER_DEFAULTS["threads"], help="0: all cores")
    p.add_argument("-o", "--output", required=True, metavar=outputs)


class Progress:
    """A tqdm bar on a terminal, nothing otherwise (or with --quiet)."""

    def __init__(self, quiet: bool, total: Optional[int], desc: str, unit: str = "it"):
        self.bar = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, unit=unit, leave=False, file=sys.stderr)

    def update(self, n: int = 1, **postfix) -> None:
        if self.bar is not None:
            self.bar.update(n)
            if postfix:
                self.bar.set_postfix(postfix, refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def say(args: argparse.Namespace, text: str) -> None:
    if not args.quiet:
        print(text)


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not np.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text}")
    return value


def non_negative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a number 0 or more, got {text!r}")
    return value


def point_bits_argument(p: argparse.ArgumentParser, default: str) -> None:
    bits = range(bixels.MIN_POINT_BITS, bixels.MAX_POINT_BITS + 1)
    p.add_argument("--point-bits", type=int, choices=bits, default=None, metavar="P",
                   help=f"boundary points on a 1/2^P sample grid, {bits.start}-{bits.stop - 1} "
                        f"(spec section 2a; {default})")


def roi_type(text: str) -> tuple[int, int, int, int]:
    parts = text.split(",")
    try:
        x0, y0, x1, y1 = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(f"ROI must be X0,Y0,X1,Y1 in output pixels, got '{text}'") from None
    return x0, y0, x1, y1


# --- make ---------------------------------------------------------------------------

def labels_from_image(path: str) -> np.ndarray:
    """Integer labels from a label image: each distinct colour is one label."""
    pixels = bixels.read_pixels(path)
    flat = pixels.reshape(-1, pixels.shape[2])
    _, labels = np.unique(flat, axis=0, return_inverse=True)
    return labels.reshape(pixels.shape[:2]).astype(np.int32)


def mask_from_image(path: str) -> np.ndarray:
    """The alpha channel of a grey+alpha or RGBA image, else its first channel."""
    pixels = bixels.read_pixels(path)
    return pixels[:, :, -1] if pixels.shape[2] in (2, 4) else pixels[:, :, 0]


def print_raster_report(args: argparse.Namespace, report) -> None:
    say(args, f"boundaries: {report.tiles_used} tiles with points, {report.junctions} junctions, "
              f"{report.merged_pieces} merged pieces, {report.dropped_loops} dropped loops, "
              f"{report.repeated_polylines} repeated polylines, "
              f"max deviation {report.max_distance:.3f} px")


def cmd_make(args: argparse.Namespace) -> None:
    """Make bixels from pixels and boundaries.

    Makes bixels whose display reproduces the pixels, with the given boundaries
    (spec section 7) or, when none is given, with boundaries detected in the
    pixels (--no-detect: no boundaries), and prints the rasteriser's report and
    the final residual.
    """
    pixels = bixels.read_pixels(args.pixels)
    height, width = pixels.shape[:2]
    boundaries = args.boundaries
    detect = boundaries == bixels._core.DETECT_BOUNDARIES or not (boundaries or args.labels or args.mask
                                                                   or args.no_detect)
    tuned = [f for f, v in (("--detect-threshold", args.detect_threshold),
                            ("--detect-min-length", args.detect_min_length)) if v is not None]
    if args.refine and args.no_detect:
        raise bixels.BixelsError("--refine moves boundaries, and --no-detect leaves none")
    if args.refine_max_shift is not None and not args.refine:
        raise bixels.BixelsError("--refine-max-shift tunes --refine: give both")
    if tuned and not detect:
        raise bixels.BixelsError(f"{tuned[0]} tunes detected boundaries: leave it out with -b, --labels, "
                                 "--mask or --no-detect")
    if detect:
        boundaries, found = bixels.detect_boundaries(
            pixels, contrast=DETECT_DEFAULTS["contrast"] if args.detect_threshold is None else args.detect_threshold,
            min_length=DETECT_DEFAULTS["min_length"] if args.detect_min_length is None else args.detect_min_length,
            return_report=True)
        say(args, f"detected {found['polylines']} boundaries ({found['junctions']} junctions) between "
                  f"{found['regions']} regions; noise {found['noise']:.2g}")
    given = dict(boundaries=boundaries,
                 labels=labels_from_image(args.labels) if args.labels else None,
                 mask=mask_from_image(args.mask) if args.mask else None)
    bar = Progress(args.quiet, args.max_iter, "make", "iter")
    try:
        img, report = bixels.make(
            pixels, **given, method=args.solver, tol=args.tol, max_iter=args.max_iter,
            filter=args.filter, model=args.model, supersample=args.supersample,
            point_bits=args.point_bits, progress=lambda i, r: bar.update(residual=f"{r:.2e}"),
            return_report=True)
    finally:
        bar.close()
    if report.raster is not None:
        print_raster_report(args, report.raster)
    if args.refine:
        shift = REFINE_DEFAULTS["max_shift"] if args.refine_max_shift is None else args.refine_max_shift
        img, refined = bixels.refine(img, pixels, max_shift=shift, method=args.solver, tol=args.tol,
                                     max_iter=args.max_iter, filter=args.filter, supersample=args.supersample,
                                     return_report=True)
        say(args, f"refined {refined.points} boundary points ({refined.moved} moved, mean "
                  f"{refined.mean_shift:.3f}, largest {refined.largest_shift:.3f} samples) in "
                  f"{refined.sweeps} sweeps: misfit {refined.error_before:.4g} -> {refined.error_after:.4g}")
        if refined.kept:
            report = refined.make
            print_raster_report(args, report.raster)
        else:
            print(f"bixels: warning: refinement not kept: make could not solve the samples of the refined "
                  f"boundaries (final residual {refined.make.final_residual:.3g}), and they showed the pixels "
                  f"worse; the bixels keep the boundaries as they were", file=sys.stderr)
    bixels.write(args.output, img, half=args.half)
    say(args, f"solver {report.method}: final residual {report.final_residual:.3g} after "
              f"{report.iterations} iterations, {report.operator_applications} operator "
              f"applications, {report.seconds:.2f} s")
    say(args, f"wrote {args.output} ({width}x{height}, {img.channels} channels)")


# --- render ---------------------------------------------------------------------------

def render_options(args: argparse.Namespace) -> dict:
    return dict(scale=args.scale, supersample=args.supersample, antialias=not args.no_antialias,
                threads=args.threads, filter=args.filter, model=args.model)


def cmd_render(args: argparse.Namespace) -> None:
    """Display bixels as anti-aliased pixels at any scale.

    Renders the bixel image enlarged (or reduced) by --scale, anti-aliased (spec
    section 6). Outputs over {strip_megapixels} megapixels are written strip by strip (TIFF).
    """
    img = bixels.read(args.input)
    out_w, out_h = bixels._core.render_size(img, args.scale)
    if args.roi is None:
        bixels.pixels.check_pixel_size(args.output, out_w, out_h)  # before the render, which may take long
    suffix = Path(args.output).suffix.lower()
    if args.roi is None and out_w * out_h > STRIP_THRESHOLD:
        if suffix not in STREAMED_FORMATS:
            raise bixels.BixelsError(
                f"a {out_w}x{out_h} render is written strip by strip, which needs a TIFF output; "
                f"'{args.output}' is not one (or render a --roi)")
        write_tiff_strips(args, img, out_w, out_h)
    else:
        pixels = bixels.render(img, roi=args.roi, **render_options(args))
        bixels.write_pixels(args.output, pixels, depth=args.depth)
        out_h, out_w = pixels.shape[:2]
    say(args, f"wrote {args.output} ({out_w}x{out_h})")


def write_tiff_strips(args: argparse.Namespace, img, out_w: int, out_h: int) -> None:
    """Renders and writes a huge output strip by strip, never holding it whole: a worker
    renders the next strip while the writer compresses the last."""
    import queue
    import threading

    from .pixels import TIFF_ROWS, write_pixel_strips

    strips: "queue.Queue" = queue.Queue(maxsize=2)
    bar = Progress(args.quiet, out_h, "render", "rows")

    def produce() -> None:
        try:
            bixels.render_strips(img, lambda y0, strip: strips.put(strip), strip_rows=TIFF_ROWS,
                                 **render_options(args))
            strips.put(None)
        except BaseException as e:  # handed to the writer, which raises it
            strips.put(e)

    def consume():
        while True:
            item = strips.get()
            if item is None:
                return
            if isinstance(item, BaseException):
                raise item
            bar.update(item.shape[0])
            yield item

    worker = threading.Thread(target=produce, daemon=True)
    worker.start()
    try:
        write_pixel_strips(args.output, (out_h, out_w, img.channels), consume(), depth=args.depth)
    finally:
        bar.close()
        worker.join(timeout=1)


# --- resize, warp ---------------------------------------------------------------------

def size_type(text: str) -> tuple[int, int]:
    try:
        width, height = (int(p) for p in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"size must be WIDTHxHEIGHT, got '{text}'") from None
    return width, height


def cmd_resize(args: argparse.Namespace) -> None:
    """Resize bixels into new bixels.

    Resamples the bixel image onto a grid --scale times finer (or coarser), or of
    --size samples: boundaries are carried over and rasterised again, samples
    evaluated (enlarging) or averaged within their own region (reducing). Prints
    what the new grid could not hold.
    """
    img = bixels.read(args.input)
    out, report = bixels.resize(img, args.scale, size=args.size, threads=args.threads,
                                point_bits=args.point_bits, return_report=True)
    bixels.write(args.output, out, half=args.half)
    print_raster_report(args, report.raster)
    say(args, f"simplified: {report.merged_points} boundary points merged, "
              f"{report.dropped_regions} regions too small for the grid dropped")
    say(args, f"wrote {args.output} ({out.width}x{out.height})")


def warp_transform(args: argparse.Namespace, img):
    """The transform the options ask for: --matrix, --rotate, --swirl or --field."""
    from . import transforms

    center = ((img.width - 1) / 2, (img.height - 1) / 2)
    if args.matrix is not None:
        return np.array(args.matrix).reshape(2, 3)
    if args.rotate is not None:
        return transforms.rotation(args.rotate, center)
    if args.swirl is not None:
        return transforms.swirl(center, min(img.width, img.height) / 2, args.swirl)
    field = bixels.read_pixels(args.field)
    if field.shape[2] < 2:
        raise bixels.BixelsError(f"displacement field '{args.field}' needs two channels (dx, dy), "
                                 f"it has {field.shape[2]}")
    return field[:, :, :2].astype(np.float64)


def matrix_type(text: str) -> list[float]:
    try:
        values = [float(p) for p in text.split(",")]
    except ValueError:
        values = []
    if len(values) != 6 or not np.all(np.isfinite(values)):
        raise argparse.ArgumentTypeError(f"matrix must be six numbers A,B,C,D,E,F, got '{text}'")
    return values


def cmd_warp(args: argparse.Namespace) -> None:
    """Warp bixels: rotate, swirl, any affine map or field.

    Moves the image by the transform and renders it enlarged by --scale,
    anti-aliased; to a .bxl output it writes the warped bixels instead, with the
    boundaries carried through the warp. Rotations and swirls turn about the
    image's centre.
    """
    img = bixels.read(args.input)
    transform = warp_transform(args, img)
    if Path(args.output).suffix.lower() in BIXEL_EXTENSIONS:
        # Display options do not apply to bixels.
        if args.scale != RENDER_DEFAULTS["scale"] or args.model is not None:
            raise bixels.BixelsError(f"'{args.output}' is bixels: --scale and --model apply to pixel outputs; "
                                     "compose a scale into the transform (--matrix) or render the result")
        out = bixels.warp_bixels(img, transform, size=args.size, threads=args.threads,
                                 point_bits=args.point_bits)
        bixels.write(args.output, out)
        say(args, f"wrote {args.output} ({out.width}x{out.height} bixels)")
        return
    if args.point_bits is not None:
        raise bixels.BixelsError(f"'{args.output}' is pixels: --point-bits applies to bixel outputs (.bxl)")
    pixels = bixels.warp(img, transform, scale=args.scale, size=args.size, threads=args.threads,
                         supersample=args.supersample, filter=args.filter, model=args.model)
    bixels.write_pixels(args.output, pixels, depth=args.depth)
    say(args, f"wrote {args.output} ({pixels.shape[1]}x{pixels.shape[0]})")


# --- info, boundaries, overlay, plugin-path --------------------------------------------

def cmd_info(args: argparse.Namespace) -> None:
    """Describe a bixel file.

    Prints size, channels and sample types, and the boundary graph: points,
    segments, junctions, dangling ends, closed loops and the share of tiles with
    boundaries.
    """
    header = bixels.read_info(args.input)
    img = bixels.read(args.input)
    s = img.boundary_stats()
    types = ", ".join(f"{n} {t}" for n, t in zip(header["channel_names"], header["channel_types"]))
    lines = [
        f"{args.input}: {img.width} x {img.height} bixels"
        + ("" if header["has_codes"] else " (a plain OpenEXR file: no boundaries)"),
        f"  channels: {types}",
        f"  compression: {header['compression']}",
        f"  display model: {header['model']}",
        f"  point bits: {header['point_bits']} (boundary points on a 1/{1 << header['point_bits']} sample grid)",
        f"  boundary points: {s['points']} in {s['tile_share']:.1%} of {s['tiles']} tiles",
        f"  segments: {s['segments']} ({s['edge_exits']} leaving the image)",
        f"  junctions: {s['junctions']}",
        f"  dangling ends: {s['dangling_ends']}",
        f"  closed loops: {s['closed_loops']}",
    ]
    print("\n".join(lines))


def cmd_boundaries(args: argparse.Namespace) -> None:
    """Export the boundary graph as SVG.

    Writes the boundaries as SVG polylines in pixel units (pixel (i, j) covers
    [i, i+1] x [j, j+1]); `bixels make -b` (with the file's --point-bits) reads them
    back to the same codes.
    """
    img = bixels.read(args.input)
    bixels.boundaries_to_svg(img, args.output)
    say(args, f"wrote {args.output} ({len(bixels.boundaries(img))} polylines)")


def cmd_overlay(args: argparse.Namespace) -> None:
    """The image with its boundaries drawn over it.

    Writes the image enlarged by --scale with the boundary segments and points
    drawn on it, as a PNG.
    """
    img = bixels.read(args.input)
    bixels.overlay(img, args.output, scale=args.scale)
    say(args, f"wrote {args.output}")


def cmd_view(args: argparse.Namespace) -> None:
    """Look at a bixel image in the browser, from 1x to 100x and beyond.

    Starts a web server on 127.0.0.1 (a free port unless --port), prints its address
    and opens the default browser on a page that reconstructs the bixels on the GPU
    (WebGL2): the wheel or a pinch zooms about the cursor, dragging pans, 1 shows 1:1,
    f fits, b draws the boundaries, s splits with plain bilinear, t switches the sRGB
    transfer off. The page's URL holds the view (#x=X&y=Y&zoom=Z), to share or come
    back to. Ctrl-C stops the server. --export writes one self-contained HTML page
    instead (the data in it), which opens from disk or any web site.
    """
    from . import view

    img = bixels.read(args.input)
    name = Path(args.input).name
    # HALF samples go to the page as half floats: exact, in half the memory.
    half = all(t == "half" for t in bixels.read_info(args.input)["channel_types"][:view.shown_channels(img)])
    if args.output:
        view.export_page(img, name, args.output, half)
        say(args, f"wrote {args.output}")
        return
    view.serve(img, name, port=args.port, open_browser=not args.no_browser, half=half)


def port_type(text: str) -> int:
    try:
        port = int(text)
    except ValueError:
        port = -1
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port must be a whole number from 0 to 65535, got {text!r}")
    return port


def cmd_plugin_path(args: argparse.Namespace) -> None:
    """The folder holding the OpenImageIO plugin.

    Prints the folder holding bixel.imageio.so, for OIIO_LIBRARY_PATH (OpenImageIO
    2.x) or OPENIMAGEIO_PLUGIN_PATH (3.x).
    """
    print(bixels.plugin_path())


def cmd_demo(args: argparse.Namespace) -> None:
    """The main job on the bundled example.

    Builds the bundled example scene, makes bixels from its pixels and exact
    boundaries, and writes the .bxl, an 8x comparison against bilinear and bicubic
    enlargement and the truth, the overlay and the boundaries SVG; prints the
    edge-band PSNR of each method.
    """
    from .demo import run_demo

    run_demo(Path(args.output), quiet=args.quiet)


# --- outputs ---------------------------------------------------------------------------

def check_output(args: argparse.Namespace) -> None:
    """Refuses an output of the wrong extension for what the command writes, or one that is
    an input (by device and inode, so through links too): writing it would destroy it."""
    if args.command not in OUTPUTS or args.output is None:
        return
    what, extensions = OUTPUTS[args.command]
    output = args.output
    if Path(output).suffix.lower() not in extensions:
        raise bixels.BixelsError(f"{args.command} writes {what}: output '{output}' must end in "
                                 f"{', '.join(extensions)}")
    for name in INPUTS:
        source = getattr(args, name, None)
        if source is not None and same_file(source, output):
            raise bixels.BixelsError(f"output '{output}' is the input '{source}': writing it would "
                                     "destroy the input; choose another output")


def same_file(a: str, b: str) -> bool:
    try:
        return Path(a).samefile(b)
    except OSError:  # either missing: not the same file (a missing input is reported when read)
        return False


# --- the parser -------------------------------------------------------------------------

EXAMPLES = {
    "make": "bixels make photo.png -o photo.bxl",
    "render": "bixels render photo.bxl --scale 8 -o big.png",
    "resize": "bixels resize photo.bxl --scale 2 -o photo-2x.bxl",
    "warp": "bixels warp photo.bxl --rotate 30 --scale 4 -o turned.png",
    "info": "bixels info photo.bxl",
    "boundaries": "bixels boundaries photo.bxl -o outlines.svg",
    "overlay": "bixels overlay photo.bxl --scale 8 -o overlay.png",
    "view": "bixels view photo.bxl",
    "plugin-path": "OIIO_LIBRARY_PATH=$(bixels plugin-path) oiiotool --iconfig bixel:scale 8 photo.bxl -o big.png",
    "demo": "bixels demo -o bixels-demo",
}


def build_parser() -> argparse.ArgumentParser:
    def common_options(default) -> argparse.ArgumentParser:
        common = argparse.ArgumentParser(add_help=False)
        common.add_argument("--quiet", "-q", action="store_true", default=default,
                            help="print nothing but errors")
        common.add_argument("--debug", action="store_true", default=default,
                            help="show tracebacks of errors")
        return common

    # Accepted before and after the command; the command's copy must not reset the other.
    common = common_options(argparse.SUPPRESS)
    parser = argparse.ArgumentParser(
        prog="bixels", parents=[common_options(False)],
        description="Bixels: picture samples with sharp embedded boundaries.")
    parser.add_argument("--version", action="version", version=f"bixels {bixels.__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name: str, run: Callable, reads_bixels: bool = True) -> argparse.ArgumentParser:
        """A subcommand, described by its function's docstring (a summary line, then the
        description); one that reads bixels takes the file first."""
        summary, _, body = inspect.cleandoc(run.__doc__).partition("\n\n")
        help = summary[0].lower() + summary[1:].rstrip(".")
        description = body.format(strip_megapixels=STRIP_THRESHOLD // 1_000_000)
        p = sub.add_parser(name, parents=[common], help=help,
                           description=f"{description}\n\nexample:\n  {EXAMPLES[name]}",
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        p.set_defaults(run=run)
        if reads_bixels:
            p.add_argument("input", metavar="IN.bxl")
        return p

    p = command("make", cmd_make, reads_bixels=False)
    p.add_argument("pixels", help="PNG, JPEG, TIFF or EXR pixels")
    given = p.add_mutually_exclusive_group()
    given.add_argument("-b", "--boundaries", metavar="SVG", help="boundaries as SVG, in pixel units")
    given.add_argument("--labels", metavar="IMAGE", help="a label image: each colour one region "
                       "(at the pixels' size or a whole multiple of it)")
    given.add_argument("--mask", metavar="IMAGE", help=f"a soft mask: boundaries at its "
                       f"{bixels._core.MASK_LEVEL:g} level (the alpha channel if it has one)")
    given.add_argument("--no-detect", action="store_true",
                       help="no boundaries at all (without -b, --labels or --mask they are detected)")
    p.add_argument("--detect-threshold", type=positive_float, default=None,
                   help="detection: the least colour step between two regions for a boundary "
                        f"(largest over the channels, pixel values 0-1; default {DETECT_DEFAULTS['contrast']:g})")
    p.add_argument("--detect-min-length", type=non_negative_float, default=None,
                   help="detection: shorter boundaries are dropped, in pixels "
                        f"(default {DETECT_DEFAULTS['min_length']:g})")
    p.add_argument("--refine", action="store_true",
                   help="move the boundaries (given or detected) to where the pixels put them, then "
                        "make the samples again; prints the misfit before and after")
    p.add_argument("--refine-max-shift", type=positive_float, default=None,
                   help="refinement: no boundary point moves farther, in samples "
                        f"(default {REFINE_DEFAULTS['max_shift']:g})")
    p.add_argument("-o", "--output", required=True, metavar="OUT.bxl")
    p.add_argument("--solver", choices=list(bixels._core.MAKE_METHODS), default=MAKE_DEFAULTS["method"],
                   help="gmres (fastest), cg (normal equations) or the paper's iteration "
                        f"(default: {MAKE_DEFAULTS['method']})")
    p.add_argument("--tol", type=positive_float, default=MAKE_DEFAULTS["tol"],
                   help=f"stop at max |display - pixels| <= tol * value range (default {MAKE_DEFAULTS['tol']:g})")
    p.add_argument("--max-iter", type=int, default=None, help="iteration limit")
    p.add_argument("--filter", choices=FILTERS, default=MAKE_DEFAULTS["filter"],
                   help="the filter that formed the pixels: box for area-sampled renders and "
                        f"cameras, tent (default: {MAKE_DEFAULTS['filter']})")
    p.add_argument("--model", choices=MODELS, default=MAKE_DEFAULTS["model"],
                   help="the display the bixels are made for: area (the bixel image averaged "
                        "over each pixel gives the pixels) or paper (the paper's display) "
                        f"(default: {MAKE_DEFAULTS['model']})")
    p.add_argument("--supersample", type=int, default=MAKE_DEFAULTS["supersample"],
                   help="q x q samples per pixel near boundaries, as in render")
    p.add_argument("--half", action="store_true", help="store samples as HALF")
    point_bits_argument(p, f"default: {bixels._core.DEFAULT_POINT_BITS} for boundaries")

    p = command("render", cmd_render)
    p.add_argument("--scale", type=positive_float, default=RENDER_DEFAULTS["scale"])
    p.add_argument("--no-antialias", action="store_true", help="point-sample: sharp and aliased")
    display_arguments(p, "q x q samples per pixel near boundaries")
    p.add_argument("--roi", type=roi_type, metavar="X0,Y0,X1,Y1",
                   help="render only these output pixels [X0, X1) x [Y0, Y1)")
    work_and_output_arguments(p, "OUT.png|.exr|.tif", pixels=True)

    p = command("resize", cmd_resize)
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--scale", type=positive_float)
    how.add_argument("--size", type=size_type, metavar="WxH")
    p.add_argument("--half", action="store_true", help="store samples as HALF")
    point_bits_argument(p, "default: the input's")
    work_and_output_arguments(p, "OUT.bxl", pixels=False)

    p = command("warp", cmd_warp)
    how = p.add_mutually_exclusive_group(required=True)
    how.add_argument("--matrix", type=matrix_type, metavar="A,B,C,D,E,F",
                     help="affine map of source to destination sample coordinates: "
                          "x' = A x + B y + C, y' = D x + E y + F")
    how.add_argument("--rotate", type=float, metavar="DEGREES", help="clockwise on screen")
    how.add_argument("--swirl", type=float, metavar="DEGREES",
                     help="turn the centre by DEGREES, falling off to 0 at the inscribed circle")
    how.add_argument("--field", metavar="IMAGE", help="displacement field (EXR or TIFF): its first "
                     "two channels give, at each destination sample, the source offset dx, dy")
    p.add_argument("--scale", type=positive_float, default=RENDER_DEFAULTS["scale"])
    p.add_argument("--size", type=size_type, metavar="WxH",
                   help="destination size in samples (default: the input's, or the field's)")
    display_arguments(p, "q x q samples per pixel")
    point_bits_argument(p, "for .bxl outputs; default: the input's")
    work_and_output_arguments(p, "OUT.png|.exr|.tif|.bxl", pixels=True)

    p = command("info", cmd_info)

    p = command("boundaries", cmd_boundaries)
    p.add_argument("-o", "--output", required=True, metavar="OUT.svg")

    p = command("overlay", cmd_overlay)
    p.add_argument("--scale", type=int, default=8)
    p.add_argument("-o", "--output", required=True, metavar="OUT.png")

    p = command("view", cmd_view)
    p.add_argument("--port", type=port_type, default=0, help="the server's port on 127.0.0.1 "
                   "(default: a free one)")
    p.add_argument("--no-browser", action="store_true", help="print the address, open no browser")
    p.add_argument("--export", dest="output", metavar="PAGE.html",
                   help="write one self-contained page (data embedded) instead of serving")

    command("plugin-path", cmd_plugin_path, reads_bixels=False)

    p = command("demo", cmd_demo, reads_bixels=False)
    p.add_argument("-o", "--output", default="bixels-demo", metavar="DIR",
                   help="output folder (default bixels-demo)")
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        check_output(args)
        args.run(args)
    except (bixels.BixelsError, OSError, MemoryError) as e:
        if args.debug:
            raise
        if isinstance(e, MemoryError):
            message = f"not enough memory: {e}" if str(e) else "not enough memory"
        elif isinstance(e, bixels.BixelsError) or not e.filename:
            message = str(e)
        else:
            message = f"{e.filename}: {e.strerror}"
        # One line, whatever a file name or an input holds (C++ messages are escaped already).
        message = message.encode("unicode_escape").decode("ascii") if not message.isprintable() else message
        print(f"bixels: error: {message}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("bixels: interrupted", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
