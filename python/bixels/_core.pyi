"""
Bixels: picture samples with sharp embedded boundaries (C++ core).
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import os
import typing
__all__: list[str] = ['BixelImage', 'BixelsError', 'BixelsFileError', 'COMPRESSIONS', 'DEFAULTS', 'DEFAULT_POINT_BITS', 'DETECT_BOUNDARIES', 'DISPLAY_MODELS', 'FILTERS', 'MAKE_METHODS', 'MASK_LEVEL', 'MAX_POINT_BITS', 'MIN_POINT_BITS', 'MakeReport', 'PAPER_POINT_BITS', 'RasterReport', 'Rasterized', 'RefineReport', 'ResizeReport', 'SVG_CHORD_TOLERANCE', 'VIEW_HEADER_TEXELS', 'VIEW_MAX_REGIONS', 'atomic_write', 'boundaries', 'check_fits_in_memory', 'check_fits_on_disk', 'codes_from_labels', 'codes_from_mask', 'detect_boundaries', 'input_file_problem', 'make', 'mask_contours', 'rasterize', 'read', 'read_info', 'read_svg', 'refine', 'refine_boundaries', 'render', 'render_size', 'render_strips', 'resize', 'scaled_size', 'view_tables', 'warp', 'warp_bixels', 'write']
class BixelsError(ValueError):
    """
    Raised when a bixels operation cannot do what it was asked.
    """
class BixelsFileError(BixelsError, OSError):
    """
    Raised when a file cannot be read or written; the message names it.
    """
class BixelImage:
    """
    A bixel image: W x H samples of C float32 channels, each with one code that places sharp
    boundaries between samples (see the spec, sections 2 and 2a).
    
    BixelImage(samples, codes=None, channel_names=None, model="area", point_bits=None)
    
    samples: array (H, W) or (H, W, C) of real numbers, stored as float32.
    codes: integer array (H, W) of codes below 2^(2 point_bits + 2): with the paper's 3 point
    bits, bytes 0-255; default no boundaries (0xC0 for 3 point bits).
    channel_names: one name per channel; default Y / Y,A / R,G,B / R,G,B,A / c0, c1, ...
    model: the display model the samples are for (spec section 6), "area" or "paper"; render
    and warp show the image with it, files store it as bixel:model.
    point_bits: p, 3 to 7 (spec section 2a): boundary points sit on a 2^p grid per sample;
    files store it as bixel:pointBits. None: the paper's 3 (uint16 codes must say theirs).
    """
    def __copy__(self) -> BixelImage:
        ...
    def __deepcopy__(self, memo: dict) -> BixelImage:
        ...
    def __init__(self, samples: typing.Any, codes: typing.Any = None, channel_names: typing.Any = None, model: str = 'area', point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def boundary_stats(self) -> dict:
        """
        Counts describing the boundary graph, as a dict: tiles; points (tiles holding a boundary
        point); segments (cut sample edges); junctions (points with 3-4 segments); dangling_ends
        (points with one segment); edge_exits (segments leaving at the image edge); closed_loops
        (independent cycles); tile_share (points / tiles).
        """
    def canonicalize_codes(self) -> None:
        """
        Rewrites the codes in the form writers store: V of the last row and H of the last column
        set, i and j zero where no tile uses them. Evaluation is unchanged.
        """
    def copy(self) -> BixelImage:
        """
        A deep copy.
        """
    def evaluate(self, points: typing.Any, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float32]:
        """
        Values of the image at points (..., 2) of (x, y) sample coordinates, as float32 (..., C).
        Sample (x, y) sits at (x, y), y down; points outside the samples take the value at the
        nearest point of the sample rectangle; NaN coordinates give NaN. threads: 0 = all cores.
        """
    def evaluate_bilinear(self, points: typing.Any) -> numpy.typing.NDArray[numpy.float32]:
        """
        Values as if no side were cut: plain bilinear interpolation of the samples.
        """
    def has_boundaries(self) -> bool:
        """
        True when some sample edge is cut.
        """
    def patch_at(self, x: typing.SupportsFloat | typing.SupportsIndex, y: typing.SupportsFloat | typing.SupportsIndex) -> dict:
        """
        The patch evaluate uses at point (x, y), for inspection and tests. Returns a dict:
        tile (tx, ty); local (dx, dy); corners, a bit mask of the tile corners the region holds
        (A=1, B=2, C=4, D=8); dangling_side and dangling_corner (0-3 for AB/BC/CD/DA and A/B/C/D)
        in the near half of a tile with one cut side, else None; coefficients, float64 (4, 4, 4):
        [oy + 1, ox + 1, :] are the coefficients of [1, dx, dy, dx*dy] weighting the sample at
        offset (ox, oy) from the tile origin, so the value is the sum of sample * (coeff . basis).
        """
    @property
    def channel_names(self) -> list[str]:
        """
        Channel names, used when writing files.
        """
    @channel_names.setter
    def channel_names(self, arg1: collections.abc.Sequence[str]) -> None:
        ...
    @property
    def channels(self) -> int:
        """
        Number of channels C.
        """
    @property
    def codes(self) -> numpy.ndarray:
        """
        The codes as a (H, W) array viewing the image's memory: uint8 with 3 point bits, else uint16.
        """
    @property
    def height(self) -> int:
        """
        Number of sample rows H.
        """
    @property
    def model(self) -> str:
        """
        The display model the samples are for, "area" or "paper" (spec section 6).
        """
    @model.setter
    def model(self, arg1: str) -> None:
        ...
    @property
    def point_bits(self) -> int:
        """
        Point bits p of the codes (spec section 2a): points on a 2^p grid per sample.
        """
    @property
    def samples(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        The samples as a float32 (H, W, C) array viewing the image's memory.
        """
    @property
    def width(self) -> int:
        """
        Number of sample columns W.
        """
class RasterReport:
    """
    What rasterising boundaries did: tiles_used (tiles holding a boundary point), junctions
    (tiles with three or four cut sides), cut_edges, merged_pieces (crossings beyond one per
    cut edge, which share its segment, and a closed loop's even crossings of an edge it does
    not cut), dropped_loops (closed loops cutting no edge: enclosing no sample, or all),
    uncut_polylines (polylines crossing no sample edge), repeated_polylines (polylines given
    before, the same points or a loop's from another start or the other way round: dropped),
    max_distance (largest distance in pixels between the input boundaries inside the tile grid
    and the stored segments).
    """
    def __repr__(self) -> str:
        ...
    def as_dict(self) -> dict:
        """
        The report's fields as a dict.
        """
    @property
    def cut_edges(self) -> int:
        ...
    @property
    def dropped_loops(self) -> int:
        ...
    @property
    def junctions(self) -> int:
        ...
    @property
    def max_distance(self) -> float:
        ...
    @property
    def merged_pieces(self) -> int:
        ...
    @property
    def repeated_polylines(self) -> int:
        ...
    @property
    def tiles_used(self) -> int:
        ...
    @property
    def uncut_polylines(self) -> int:
        ...
class Rasterized:
    """
    Codes made from boundaries, and the report of how.
    """
    def __repr__(self) -> str:
        ...
    @property
    def codes(self) -> numpy.ndarray:
        """
        The codes (height, width), uint8 with 3 point bits, else uint16, in the writers' canonical form.
        """
    @property
    def height(self) -> int:
        ...
    @property
    def point_bits(self) -> int:
        """
        Point bits of the codes.
        """
    @property
    def report(self) -> RasterReport:
        """
        A RasterReport.
        """
    @property
    def width(self) -> int:
        ...
class MakeReport:
    """
    What bixels.make's solver did.
    """
    def __repr__(self) -> str:
        ...
    def as_dict(self) -> dict:
        """
        The report's fields as a dict.
        """
    @property
    def converged(self) -> bool:
        """
        True when the returned samples show the pixels to tol (or to float32 rounding). Not always possible under the model "area": a sample no supersample sees (unseen_samples) leaves the display singular, regions small next to the supersample spacing leave it near singular; the solve then stops once 60 iterations have not halved the residual (with max_iter None).
        """
    @property
    def final_residual(self) -> float:
        """
        The residual of the returned float32 samples, relative to the value range; float32 rounding can leave it above tol when the range is small next to the values.
        """
    @property
    def iterations(self) -> int:
        ...
    @property
    def method(self) -> str:
        """
        "gmres", "cg" or "paper".
        """
    @property
    def operator_applications(self) -> int:
        """
        Products with the display operator or its transpose in the solve.
        """
    @property
    def raster(self) -> RasterReport | None:
        """
        The RasterReport of the boundaries, labels or mask make rasterised; None when given codes.
        """
    @property
    def residuals(self) -> list[float]:
        """
        max |render(S, 1) - P| over the value range of P: at S = P, then after each iteration.
        """
    @property
    def seconds(self) -> float:
        """
        Time to assemble the operator and solve.
        """
    @property
    def unknowns(self) -> int:
        """
        Samples solved for, per channel: every sample under the model "area", those whose display reads a boundary under "paper".
        """
    @property
    def unseen_samples(self) -> int:
        """
        Under the model "area": samples no pixel's display weighs (their region a sliver no supersample falls in), and samples a solve short of the pixels sent far beyond them (a direction the display hardly sees), kept at their pixel values.
        """
class ResizeReport:
    """
    What resizing or warping a bixel image did. raster: the RasterReport of rasterising the
    mapped boundaries into the new codes (its max_distance: the largest deviation of the new
    boundaries from the mapped old ones, in new samples). source_points, source_junctions: the
    source's boundary points and junctions. merged_points: source points that fell into a new
    tile already holding one (the rasteriser keeps one point per tile). vanished_regions:
    source regions (connected components of samples over intact sample edges) that no new
    sample falls in; dropped_regions of them were islands inside one other region, whose
    boundaries (dropped_segments source segments) were dropped. averaged_samples: new samples
    averaged over their footprint (where the map shrinks); region_limited_samples: those whose
    footprint reached into another region, which was left out of the average.
    unmapped_points: boundary points the map could not take, left out. max_inverse_residual:
    with only an inverse transform, the largest |inverse(q) - p| of the boundary points placed
    by Newton's method, in source samples.
    """
    def __repr__(self) -> str:
        ...
    def as_dict(self) -> dict:
        """
        The report's fields as a dict.
        """
    @property
    def averaged_samples(self) -> int:
        ...
    @property
    def dropped_regions(self) -> int:
        ...
    @property
    def dropped_segments(self) -> int:
        ...
    @property
    def max_inverse_residual(self) -> float:
        ...
    @property
    def merged_points(self) -> int:
        ...
    @property
    def raster(self) -> RasterReport:
        ...
    @property
    def region_limited_samples(self) -> int:
        ...
    @property
    def source_junctions(self) -> int:
        ...
    @property
    def source_points(self) -> int:
        ...
    @property
    def unmapped_points(self) -> int:
        ...
    @property
    def vanished_regions(self) -> int:
        ...
class RefineReport:
    """
    What bixels.refine and refine_boundaries did.
    """
    def __repr__(self) -> str:
        ...
    def as_dict(self) -> dict:
        """
        The report's fields as a dict.
        """
    @property
    def error_after(self) -> float:
        """
        The same at the refined boundaries; never above error_before.
        """
    @property
    def error_before(self) -> float:
        """
        The pooled misfit of the local two-colour area fits at the given boundaries (a root mean square of the Huber loss, in pixel value units).
        """
    @property
    def kept(self) -> bool:
        """
        refine: False when make could not solve the samples of the refined boundaries (make.converged) and they showed the pixels at scale 1 worse than the image's own; the image is then returned as it was.
        """
    @property
    def largest_shift(self) -> float:
        """
        Largest distance a point moved.
        """
    @property
    def make(self) -> MakeReport | None:
        """
        refine's MakeReport (with the refined boundaries' RasterReport); None from refine_boundaries.
        """
    @property
    def mean_shift(self) -> float:
        """
        Mean distance the points moved, in samples.
        """
    @property
    def moved(self) -> int:
        """
        Points that moved.
        """
    @property
    def noise(self) -> float:
        """
        The pixels' estimated noise deviation, which scales the robust loss.
        """
    @property
    def points(self) -> int:
        """
        Boundary points near the image, fitted or moved with their neighbours.
        """
    @property
    def sweeps(self) -> int:
        """
        Sweeps that lowered the misfit and were kept.
        """
def atomic_write(path: os.PathLike | str | bytes, write: collections.abc.Callable, what: str = 'file') -> None:
    """
    Writes a file atomically with the writer bixels.write uses (C++ AtomicFile): calls
    write(tmp) with the name of a new temporary beside path, then syncs it and renames it over
    path; on any failure the temporary goes and the old file stays. An existing path must be
    a regular file this user may write, and keeps its mode; a symbolic link is written
    through (its target is replaced). Raises BixelsFileError "cannot write <what> '<path>':
    <reason>".
    """
def boundaries(img: BixelImage) -> list:
    """
    The boundary graph of a BixelImage as a list of float64 (N, 2) arrays of (x, y) sample
    coordinates: chains between junctions and ends, then closed loops (first point repeated). A
    side cut on the edge of the tile grid runs on perpendicular to the image's outer edge, half
    a sample beyond the outermost samples.
    """
def check_fits_in_memory(bytes: typing.SupportsFloat | typing.SupportsIndex, what: str) -> None:
    """
    Raises BixelsError when bytes for what exceed this machine's memory (or the process's limit).
    """
def check_fits_on_disk(path: str, bytes: typing.SupportsFloat | typing.SupportsIndex, what: str) -> None:
    """
    Raises BixelsFileError when the file system of path has fewer than bytes free for what.
    """
def codes_from_labels(labels: typing.Any, factor: typing.SupportsInt | typing.SupportsIndex = 1, corner_angle: typing.SupportsFloat | typing.SupportsIndex = 0.5235987755982988, threads: typing.SupportsInt | typing.SupportsIndex = 0, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> Rasterized:
    """
    Codes from an integer label map of shape (H * factor, W * factor): every sample edge joining
    samples of different labels is cut, and the boundary points follow the labels' boundaries
    (at factor 1, midway between the samples; at higher factors, as the finer map places them).
    Returns Rasterized for the W x H samples. Other arguments as in rasterize.
    """
def codes_from_mask(alpha: typing.Any, factor: typing.SupportsInt | typing.SupportsIndex = 1, level: typing.SupportsFloat | typing.SupportsIndex = 0.5, corner_angle: typing.SupportsFloat | typing.SupportsIndex = 0.5235987755982988, threads: typing.SupportsInt | typing.SupportsIndex = 0, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> Rasterized:
    """
    Codes from a soft mask (alpha) of shape (H * factor, W * factor): its level iso-contours,
    found by marching squares with linear interpolation, rasterised as vector boundaries.
    Returns Rasterized for the W x H samples. Other arguments as in rasterize.
    """
def detect_boundaries(pixels: typing.Any, *, contrast: typing.SupportsFloat | typing.SupportsIndex = 0.06, min_length: typing.SupportsFloat | typing.SupportsIndex = 2.0, min_region: typing.SupportsInt | typing.SupportsIndex = 6, threads: typing.SupportsInt | typing.SupportsIndex = 0, return_report: bool = False) -> typing.Any:
    """
    Sub-pixel boundaries of area-sampled pixels (H, W) or (H, W, C) (values 0-1, as read_pixels
    gives them), as a list of float64 (N, 2) polylines of (x, y) sample coordinates (pixel (x, y)
    centred on (x, y)), junctions shared, which rasterize and make accept. Regions are found
    first (pixels whose 3 x 3 block is a plane within the noise, joined); each pixel between two
    regions is unmixed into the fraction it holds of one against the other, and carries the
    straight boundary that covers exactly that fraction, with the normal fitting its 3 x 3 block
    best (piecewise-linear interface reconstruction). contrast: the least colour step (largest
    over the channels) between two regions for a boundary; min_length: shorter polylines are
    dropped; min_region: the fewest smooth pixels a region needs. return_report=True also
    returns a dict: noise (estimated standard deviation), regions, edge_pixels, polylines,
    junctions.
    """
def input_file_problem(path: os.PathLike | str | bytes) -> str | None:
    """
    What keeps path from being read as an input file (missing, a folder, a FIFO or device), found without opening it; None when it can be read. The readers' one check.
    """
def make(pixels: typing.Any, codes: typing.Any = None, *, boundaries: typing.Any = None, labels: typing.Any = None, mask: typing.Any = None, return_report: bool = False, method: str = 'gmres', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06, max_iter: typing.Any = None, filter: str = 'box', supersample: typing.SupportsInt | typing.SupportsIndex = 4, model: str = 'area', step: typing.SupportsFloat | typing.SupportsIndex = 1.0, threads: typing.SupportsInt | typing.SupportsIndex = 0, progress: typing.Any = None, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, max_points: typing.SupportsInt | typing.SupportsIndex = 2000000, max_shapes: typing.SupportsInt | typing.SupportsIndex = 40000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> typing.Any:
    """
    The bixel image whose display at scale 1 reproduces pixels: D(S) = P, with D the display
    (render at scale 1) under the model and filter that formed the pixels, for the given
    boundaries, so that render(make(P, ...)) (with the same filter) returns P to the solver's
    tolerance, where that is possible (see MakeReport.converged).
    
    pixels: (H, W) or (H, W, C) real numbers. Boundaries, at most one of (none: no boundaries):
    codes, (H, W) codes (uint8 bytes for 3 point bits); boundaries, an SVG file, a list of (N, 2) polylines in
    sample coordinates (both through rasterize), a Rasterized, or "detect": those
    detect_boundaries finds in the pixels (with its defaults); labels, an integer label map of
    shape (H * f, W * f) for an integer factor f (through codes_from_labels); mask, a soft mask
    of that shape, with boundaries at its 0.5 level (through codes_from_mask).
    
    model: "area" (the pixels are the filter's average of the bixel image, as a renderer or
    camera forms them; every sample is an unknown) or "paper" (the paper's display; only samples
    whose display reads a boundary are unknowns), which the image carries. filter: the filter
    that formed the pixels, "box" (area sampling) or "tent". method: "gmres" (restarted GMRES,
    fewest operator applications), "cg" (conjugate gradients on the normal equations) or "paper"
    (the paper's S <- S - step * (D(S) - P), step in (0, 2)). tol: stop once
    max |D(S) - P| <= tol * (max P - min P). max_iter: None for the method's default.
    supersample, threads: as in render. max_crossings, max_points, max_shapes: the work limits
    of rasterising boundaries (rasterize). point_bits: p of the codes, 3 to 7 (spec section
    2a); None: 3 for codes given or none, DEFAULT_POINT_BITS for boundaries, labels and masks
    (uint16 codes must say theirs). progress: called as progress(iteration, residual)
    after each iteration.
    
    Returns a BixelImage, or (BixelImage, MakeReport) with return_report=True.
    """
def mask_contours(alpha: typing.Any, factor: typing.SupportsInt | typing.SupportsIndex = 1, level: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> list:
    """
    The mask's level iso-contours as (N, 2) arrays in sample coordinates (what codes_from_mask rasterises).
    """
def rasterize(boundaries: typing.Any, width: typing.SupportsInt | typing.SupportsIndex, height: typing.SupportsInt | typing.SupportsIndex, *, scale: typing.SupportsFloat | typing.SupportsIndex | None = None, corner_angle: typing.SupportsFloat | typing.SupportsIndex = 0.5235987755982988, threads: typing.SupportsInt | typing.SupportsIndex = 0, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, max_points: typing.SupportsInt | typing.SupportsIndex = 2000000, max_shapes: typing.SupportsInt | typing.SupportsIndex = 40000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> Rasterized:
    """
    Codes for a width x height image from vector boundaries, following the spec's rules: one
    boundary point per tile, segments between 4-adjacent tiles, and every sample edge the
    boundaries separate cut and no other. An open polyline separates every edge it crosses; a
    closed loop the edges whose two samples lie on different sides of it, so a loop enclosing
    no sample is dropped. Crossings sharing one edge merge into its segment.
    (cpp/include/bixels/rasterize.hpp has the full rules, with how points are placed.)
    
    boundaries: an SVG file (read as read_svg reads it; scale overrides fitting its canvas to
    the image) or a list of (N, 2) arrays of (x, y) sample coordinates, closed where the last
    point repeats the first. corner_angle: vertices turning by more than this (radians) are
    kept as boundary points. threads: 0 for all cores; the result is the same for any number.
    max_crossings: the work limit, tile sides the boundaries may cross (counted before any
    work; each costs a few hundred bytes). max_points, max_shapes: the SVG reader's work
    limits (read_svg). point_bits: p, 3 to 7 (spec section 2a), boundary points on a 2^p grid
    per sample; None: DEFAULT_POINT_BITS.
    
    Returns a Rasterized: .codes ((height, width), uint8 for 3 point bits, else uint16) and
    .report (a RasterReport).
    """
def read(path: os.PathLike | str | bytes, *, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> BixelImage:
    """
    Reads a bixel file (spec section 8) into a BixelImage. A plain OpenEXR file without a
    bixel.code channel gives an image with no boundaries. Samples come back as float32 (HALF
    values exactly), codes as stored. Raises BixelsFileError naming the file and the problem:
    missing, not OpenEXR, truncated or corrupt, bixel:pointBits outside 3-7, bixel.code not
    UINT or holding codes above what bixel:pointBits allows (255 for 3), sub-sampled
    channels, a data window not starting at (0, 0), more than 2**28 samples. threads:
    OpenEXR's decompression threads, 0 = all cores.
    """
def read_info(path: os.PathLike | str | bytes) -> dict:
    """
    The header of a bixel (or plain OpenEXR) file, checked as read() checks it, without
    reading the pixels: a dict with width, height, channel_names, channel_types ("half" or
    "float" per sample channel), has_codes, version (0 for a plain EXR), point_bits
    (bixel:pointBits, 3 when absent), model, compression and attributes (the other str/int/float header attributes).
    """
def read_svg(path: os.PathLike | str | bytes, width: typing.SupportsInt | typing.SupportsIndex, height: typing.SupportsInt | typing.SupportsIndex, scale: typing.SupportsFloat | typing.SupportsIndex | None = None, max_points: typing.SupportsInt | typing.SupportsIndex = 2000000, max_shapes: typing.SupportsInt | typing.SupportsIndex = 40000) -> list:
    """
    The boundaries drawn in an SVG file as float64 (N, 2) arrays of (x, y) sample coordinates, for
    a width x height image. SVG user units are the image's pixels, pixel (i, j) covering
    [i, i+1] x [j, j+1], so SVG point (u, v) is sample point (u - 0.5, v - 0.5); the drawing's
    canvas (its width x height, else its viewBox) is fitted to the image unless scale (image pixels
    per SVG pixel) is given. Paths (lines, arcs, quadratic and cubic curves), polylines, polygons,
    lines, rects, circles and ellipses count, through nested groups, nested <svg>, <use>,
    transforms and units; curves are flattened to within SVG_CHORD_TOLERANCE pixel. Closed shapes
    repeat their first point. Embedded images are skipped; text is refused.
    
    Work limits, beyond which a drawing is refused rather than left to exhaust memory and time:
    max_points, points as written (each path command's points, repeats after one command letter
    included, a closepath as one, each pair of a points list; <use> copies count again) and again
    the points the shapes flatten to; max_shapes, shape elements (<use> copies included; elements
    of any kind may number ten times this).
    Elements nested over 200 deep and files over 256 MiB are refused too.
    
    Raises BixelsFileError when the file cannot be read (or is not a regular file), BixelsError
    (naming the file, and the element and its line where there is one) when it is not an SVG
    this reads, holds no boundaries, or exceeds a limit (naming it and how to raise it).
    """
def refine(img: BixelImage, pixels: typing.Any, *, max_shift: typing.SupportsFloat | typing.SupportsIndex = 0.5, iterations: typing.SupportsInt | typing.SupportsIndex = 6, threads: typing.SupportsInt | typing.SupportsIndex = 0, method: str = 'gmres', tol: typing.SupportsFloat | typing.SupportsIndex = 1e-06, max_iter: typing.Any = None, filter: str = 'box', supersample: typing.SupportsInt | typing.SupportsIndex = 4, return_report: bool = False) -> typing.Any:
    """
    The bixel image made again from pixels (those it was made from, (H, W) or (H, W, C)) with
    its boundaries refined: its boundary graph moved by refine_boundaries, rasterised with its
    point bits (so boundaries may cross other tiles than before), and the samples solved with
    make under its display model. For fixed boundaries make reproduces the pixels exactly, so
    what refinement lowers is the misfit of the piecewise-flat scene the boundaries imply
    (RefineReport.error_before, error_after). method, tol, max_iter, filter, supersample: as in
    make.
    Returns a BixelImage, or (BixelImage, RefineReport) with return_report=True.
    max_shift: no boundary point moves farther, in samples; iterations: sweeps
    over the points at most (they stop once the misfit no longer falls); threads: 0 for all
    cores.
    """
def refine_boundaries(boundaries: collections.abc.Iterable, pixels: typing.Any, *, max_shift: typing.SupportsFloat | typing.SupportsIndex = 0.5, iterations: typing.SupportsInt | typing.SupportsIndex = 6, threads: typing.SupportsInt | typing.SupportsIndex = 0, return_report: bool = False) -> typing.Any:
    """
    Boundaries (a list of (N, 2) polylines in sample coordinates) moved to where the
    area-sampled pixels (H, W) or (H, W, C) put them: near each boundary point the pixels are
    fitted as area averages of two flat colours on either side of the local boundary, under a
    robust loss, and the point moves along the boundary's normal to the best fit; junctions and
    ends follow their arms. The polylines come back with about a sample between points near the
    image (corners kept) and split at junctions (where one ends on another's vertex, or several
    share one), so every junction ends its arms.
    Returns float64 (N, 2) polylines, or (polylines, RefineReport) with return_report=True.
    max_shift: no boundary point moves farther, in samples; iterations: sweeps
    over the points at most (they stop once the misfit no longer falls); threads: 0 for all
    cores.
    """
def render(img: BixelImage, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, supersample: typing.SupportsInt | typing.SupportsIndex = 4, antialias: bool = True, threads: typing.SupportsInt | typing.SupportsIndex = 0, filter: str = 'box', model: typing.Any = None, roi: typing.Any = None) -> numpy.typing.NDArray[numpy.float32]:
    """
    Display a bixel image as pixels at any scale > 0 (spec section 6).
    
    Returns float32 (H', W', C) with W' = round(W * scale), H' = round(H * scale); output pixel
    (u, v) has its centre at sample coordinate ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5).
    model: None (the image's own, img.model), "area" or "paper". Under "area" each output pixel
    is the bixel image filtered over the pixel's footprint: the boundary-free bilinear part
    exactly, the residue (with boundaries minus bilinear) from supersample x supersample points
    where the footprint meets a boundary tile. Under "paper" (the paper's display) the bilinear
    part is taken at the pixel centre. filter: "box" (the pixel's footprint: area sampling) or
    "tent" (one output pixel radius). antialias=False point-samples the bixel image at the
    pixel centres instead (sharp, aliased). roi=(x0, y0, x1, y1) renders only output pixels
    [x0, x1) x [y0, y1), exactly as the corresponding crop of the whole render. threads: 0 =
    all cores.
    """
def render_size(img: BixelImage, scale: typing.SupportsFloat | typing.SupportsIndex) -> tuple[int, int]:
    """
    (width, height) of render(img, scale): round(W * scale) x round(H * scale), halves up.
    """
def render_strips(img: BixelImage, sink: collections.abc.Callable, strip_rows: typing.SupportsInt | typing.SupportsIndex = 256, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, supersample: typing.SupportsInt | typing.SupportsIndex = 4, antialias: bool = True, threads: typing.SupportsInt | typing.SupportsIndex = 0, filter: str = 'box', model: typing.Any = None) -> None:
    """
    Render strip by strip, for outputs too large to hold: calls sink(y0, strip) for consecutive
    float32 strips (rows, W', C) of at most strip_rows output rows, top to bottom. The strips
    put together equal render(img, ...) with the same options.
    """
def resize(img: typing.Any, scale: typing.Any = None, *, size: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 0, return_report: bool = False, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> typing.Any:
    """
    A BixelImage on a new sample grid (paper section 4.2): scale (a number, or (sx, sy)) gives
    round(W * sx) x round(H * sy) samples, halves up; size=(width, height) gives that grid.
    New sample X sits at source (X + 0.5) / s - 0.5 on each axis, as OpenImageIO's resize.
    Enlarging evaluates the source there, region by region; reducing averages each new
    sample's footprint on its own side of the boundaries only. The boundaries are mapped to the
    new grid and rasterised again; islands too small for it are dropped. return_report=True
    returns (BixelImage, ResizeReport). threads: 0 = all cores. max_crossings: the rasteriser's
    work limit (rasterize). point_bits: the new codes' (3 to 7); None keeps the source's.
    """
def scaled_size(size: typing.SupportsInt | typing.SupportsIndex, scale: typing.SupportsFloat | typing.SupportsIndex) -> int:
    """
    round(size * scale), halves up: the one size rule of render, warp and resize.
    """
def view_tables(img: BixelImage, channels: typing.SupportsInt | typing.SupportsIndex, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> tuple[numpy.typing.NDArray[numpy.int32], numpy.typing.NDArray[numpy.float32]]:
    """
    What a GPU needs to display img (the viewer, bixels view): (tile_record, records).
    tile_record: int32 (H-1, W-1), each tile's record index or -1 for a tile with no cut side.
    records: float32 (N, VIEW_HEADER_TEXELS + VIEW_MAX_REGIONS * channels, 4), per boundary tile:
    (bpx, bpy, cut sides as bits, cut count), the four sides' crossing parameters, then each
    region slot's residue (with boundaries minus bilinear) for the first `channels` channels as
    coefficients of (1, dx, dy, dx dy), made by the patch code render uses. Region slots: sector k
    starts at the k-th crossing in walk order A -> B -> C -> D; a dangling end's slots 0 and 1 are
    the near parts holding the cut side's first and second corner.
    """
def warp(img: BixelImage, transform: typing.Any, scale: typing.SupportsFloat | typing.SupportsIndex = 1.0, size: typing.Any = None, supersample: typing.SupportsInt | typing.SupportsIndex = 4, antialias: bool = True, filter: str = 'box', model: typing.Any = None, background: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float32]:
    """
    The image moved by `transform`, then shown enlarged by `scale` as anti-aliased pixels
    (paper section 4.2); bixels.warp_bixels gives the warped bixels instead.
    
    Coordinates are sample coordinates: sample (x, y) sits at the point (x, y), y down.
    `transform` is one of
    - a (2, 3) affine matrix taking source points to destination points,
      x' = m[0,0] x + m[0,1] y + m[0,2], y' = m[1,0] x + m[1,1] y + m[1,2];
    - a callable f(x, y) -> (xs, ys), the *inverse* map: given float64 arrays of destination
      coordinates it returns the source coordinates shown there, arrays of the same size. It
      is called from the calling thread in large batches; its exceptions propagate;
    - a displacement field, an (H, W, 2) array at the destination samples: destination point p
      shows source point p + field(p), the field interpolated bilinearly.
    bixels.transforms makes rotations, swirls, homographies and fields.
    
    The destination has size = (width, height) samples: by default the field's size for a
    displacement field, else the source image's. Returns float32 (round(height * scale),
    round(width * scale), C) as bixels.render does: output pixel (u, v) has its centre at
    destination point ((u + 0.5) / scale - 0.5, (v + 0.5) / scale - 0.5). The display options
    (model, filter, supersample, antialias) are render's, with its defaults: under the model
    "area" (the image's unless `model` says otherwise) the value is the bixel image filtered
    over the pixel's mapped footprint, estimated from its supersample x supersample
    inverse-mapped points; under "paper" it is the boundary-free bilinear image at the
    inverse-mapped centre plus the filtered residue at those points. Boundaries stay sharp
    under any warp; with the identity the result is bixels.render(img, scale) (under "area" to
    the supersampling's error, as render integrates the bilinear part exactly).
    antialias=False point-samples the bixel image at the mapped pixel centres.
    
    background=None: source points outside the samples take the value at the nearest point of
    the image, as evaluation does. A background (one number, or one value per channel) makes
    the image cover [-0.5, W - 0.5] x [-0.5, H - 0.5] and the filtered share of supersamples
    outside it show the background: an anti-aliased edge (a zero background with premultiplied
    alpha makes the outside transparent). threads: 0 = all cores.
    """
def warp_bixels(img: typing.Any, transform: typing.Any, size: typing.Any = None, threads: typing.SupportsInt | typing.SupportsIndex = 0, return_report: bool = False, max_crossings: typing.SupportsInt | typing.SupportsIndex = 10000000, point_bits: typing.SupportsInt | typing.SupportsIndex | None = None) -> typing.Any:
    """
    The bixel image resampled through a transform into a new BixelImage of size=(width,
    height) samples (default: a displacement field's size, else the source's). transform: a
    (2, 3) affine matrix source -> destination, a callable f(x, y) -> (xs, ys) taking
    destination coordinates to source ones, or an (H, W, 2) displacement field at the
    destination samples (source = p + field(p)), as bixels.warp takes it. The new image keeps
    the source's model. Samples: the source evaluated at the inverse-mapped position where the
    map enlarges, its region-aware footprint average where it shrinks. Boundaries: mapped forward (recovered by Newton's method when only the inverse is
    given), subdivided to at most 0.25 destination samples per segment under non-affine maps,
    and rasterised again. return_report=True returns (BixelImage, ResizeReport). max_crossings:
    the rasteriser's work limit (rasterize). point_bits: as in resize.
    """
def write(path: os.PathLike | str | bytes, img: BixelImage, half: bool = False, compression: str = 'zip', attributes: typing.Any = None, *, threads: typing.SupportsInt | typing.SupportsIndex = 0) -> None:
    """
    Writes a BixelImage as a bixel file: the sample channels (FLOAT, or HALF with half=True:
    finite samples beyond HALF's 65504 are refused, not stored as inf),
    a UINT bixel.code channel with the canonicalized codes, bixel:version 1,
    bixel:pointBits (the image's point_bits) and bixel:model (the image's model). compression: none, rle, zips, zip (default), piz (lossless); pxr24,
    b44, b44a, dwaa, dwab (lossy for samples; codes always exact). attributes: a dict of
    extra header attributes (str, int or float). The file is written beside the destination
    and renamed into place (atomic_write, whose rules the destination must meet), so a failed
    write keeps any old file. Raises BixelsFileError when
    the file cannot be written, BixelsError for bad arguments. threads: OpenEXR's compression
    threads, 0 = all cores.
    """
COMPRESSIONS: tuple = ('none', 'rle', 'zips', 'zip', 'piz', 'pxr24', 'b44', 'b44a', 'dwaa', 'dwab')
DEFAULTS: dict = {'render': {'scale': 1.0, 'supersample': 4, 'filter': 'box', 'threads': 0, 'antialias': True}, 'make': {'method': 'gmres', 'tol': 1e-06, 'filter': 'box', 'model': 'area', 'supersample': 4, 'step': 1.0, 'threads': 0}, 'detect': {'contrast': 0.06, 'min_length': 2.0, 'min_region': 6}, 'refine': {'max_shift': 0.5, 'iterations': 6}}
DEFAULT_POINT_BITS: int = 6
DETECT_BOUNDARIES: str = 'detect'
DISPLAY_MODELS: tuple = ('area', 'paper')
FILTERS: tuple = ('box', 'tent')
MAKE_METHODS: tuple = ('gmres', 'cg', 'paper')
MASK_LEVEL: float = 0.5
MAX_POINT_BITS: int = 7
MIN_POINT_BITS: int = 3
PAPER_POINT_BITS: int = 3
SVG_CHORD_TOLERANCE: float = 0.02
VIEW_HEADER_TEXELS: int = 2
VIEW_MAX_REGIONS: int = 4
__version__: str = '0.1.0'
