// Shared declarations of the bixels._core binding files: one file per concept, each
// adding its part to the module.
#pragma once

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bixels/coordinate_map.hpp"
#include "bixels/image.hpp"
#include "bixels/make.hpp"
#include "bixels/output_size.hpp"
#include "bixels/polyline.hpp"
#include "bixels/rasterize.hpp"
#include "bixels/svg_reader.hpp"
#include "bixels/render.hpp"

namespace bixels::python {

namespace py = pybind11;

void bind_image(py::module_& m);
void bind_io(py::module_& m);
void bind_render(py::module_& m);
void bind_make(py::module_& m);
void bind_boundaries(py::module_& m);
void bind_svg(py::module_& m);
void bind_resize(py::module_& m);
void bind_warp(py::module_& m);
void bind_view(py::module_& m);
void bind_detect(py::module_& m);
void bind_refine(py::module_& m);

// np.asarray for the bindings: anything array-like, else an Error naming `what`.
py::array as_array(const py::handle& obj, const std::string& what);
// Throws an Error unless the array's dtype kind is one of `kinds` (numpy's letters, e.g.
// "fiu" for real numbers): "<what> must hold <expected>, got dtype ...".
void require_kind(const py::array& a, const char* kinds, const std::string& what, const char* expected);
// Render's keyword arguments as options (the filter and model by name, model None: the
// image's); checked where used.
RenderOptions render_options(double scale, int supersample, bool antialias, int threads,
                             const std::string& filter, const py::object& model);
// bixels.rasterize, codes_from_labels and codes_from_mask (boundary_bindings.cpp), for make.
// Options checked (corner_angle in [0, pi]); the others are checked by the rasteriser.
// point_bits None: the rasteriser's default.
RasterizeOptions raster_options(double corner_angle, int threads, long long max_crossings,
                                std::optional<int> point_bits);
Rasterized rasterize_boundaries(const py::object& boundaries, int width, int height, std::optional<double> scale,
                                const RasterizeOptions& options, const SvgLimits& svg_limits = {});
Rasterized labels_to_codes(const py::object& labels, int factor, const RasterizeOptions& options);
Rasterized mask_to_codes(const py::object& alpha, int factor, double level, const RasterizeOptions& options);
// A BixelImage from Python's arguments (image_bindings.cpp): BixelImage(samples, codes, ...).
// op and what name the call and the samples in errors.
Image image_from_arrays(const py::object& samples, const py::object& codes, const py::object& channel_names,
                        const std::string& model, int point_bits, const char* op = "BixelImage",
                        const char* what = "samples");
// The make options refine shares with make, from make's arguments (max_iter: None for the
// method's default, else 1 or more).
MakeOptions make_options(const std::string& method, double tol, const py::object& max_iter, const std::string& filter,
                         int supersample, int threads);
// Polylines as a list of float64 (N, 2) numpy arrays of (x, y), and back (op names the
// operation in errors).
py::list polylines_to_arrays(const std::vector<Polyline>& lines);
std::vector<Polyline> polylines_from(const py::iterable& items, const char* op);
// size=(width, height): two whole numbers from 1 to INT_MAX, else an Error naming `what`.
void parse_size(const py::object& size, const std::string& what, int& width, int& height);
// A float32 (height, width, channels) array for an operation's output pixels, refused in one
// line naming the operation and sizes when it cannot fit in memory (output_size.hpp).
py::array_t<float> output_pixels(int width, int height, int channels, const std::string& operation);
// "(H, W, C)": an array's shape as numpy prints it.
std::string shape_text(const py::array& a);

// A Python transform for resampling, in one of three forms: a (2, 3) affine matrix mapping
// source sample coordinates to destination ones; a callable f(x, y) -> (xs, ys) taking
// float64 arrays of destination coordinates to source ones (the inverse map); or a
// displacement field, an (H, W, 2) array at the destination samples with source = p + d(p).
struct Transform {
    std::unique_ptr<CoordinateMap> inverse;  // destination -> source, always set
    std::unique_ptr<CoordinateMap> forward;  // source -> destination, set for affine only
    int field_width = 0, field_height = 0;   // a displacement field's size, else 0
};
Transform to_transform(const py::object& transform);

// Raised as Python's MemoryError with its message (module.cpp translates it; a bare
// std::bad_alloc arrives as a MemoryError too).
class OutOfMemory : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// "18000 x 18000 float32": an array's shape and dtype, for messages.
std::string array_text(const py::array& a);

[[noreturn]] void conversion_out_of_memory(const py::array& a, const py::dtype& to, const std::string& op,
                                           const std::string& what);

// Inputs C++ reads with the GIL released: a copy numpy makes now, never the caller's own
// buffer, which another thread could write meanwhile (numpy writes without the GIL).
enum class Copy { if_needed, always };

// The array as a C-ordered T array, converted (or copied) by numpy. A conversion numpy cannot
// allocate raises MemoryError naming the operation, the argument and the size it needed:
// "codes_from_mask: not enough memory to convert mask (18000 x 18000 float32 to float64, 2.4 GiB)";
// other conversion errors propagate as numpy raised them.
template <class T>
py::array_t<T, py::array::c_style | py::array::forcecast> converted(const py::array& a, const std::string& op,
                                                                     const std::string& what,
                                                                     Copy copy = Copy::if_needed) {
    using Out = py::array_t<T, py::array::c_style | py::array::forcecast>;
    try {
        Out out(py::reinterpret_borrow<py::object>(a));  // throws error_already_set, unlike ensure
        if (copy == Copy::always && out.ptr() == a.ptr())
            out = Out(out.attr("copy")());
        return out;
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_MemoryError)) throw;
        conversion_out_of_memory(a, py::dtype::of<T>(), op, what);
    }
}

// Python may write an image's buffers at any time through numpy views of them (img.samples,
// img.codes and views of those), and numpy does so without the GIL: C++ reading the image,
// with or without the GIL, could see codes change between two reads and build inconsistent
// structures from them. An ImageRead is the image C++ may read: the image itself while no view
// of its buffers lives (the common case, at no cost), else a copy taken now. While it reads
// the image itself, new views of it are read-only and the image's setters refuse, naming `op`.
// Make it with the GIL held, before releasing it, and let it end with the GIL held.
class ImageRead {
public:
    ImageRead(const Image& img, const char* op);
    ~ImageRead();
    ImageRead(const ImageRead&) = delete;
    ImageRead& operator=(const ImageRead&) = delete;
    const Image& image() const { return copy_ ? *copy_ : *original_; }
    bool copied() const { return bool(copy_); }

private:
    const Image* original_;
    std::optional<Image> copy_;
};

// The image's codes for operations reading only them (the boundary graph): the image's own
// while no view lives, else a copy. Same rules as ImageRead.
class CodesRead {
public:
    CodesRead(const Image& img, const char* op);
    ~CodesRead();
    CodesRead(const CodesRead&) = delete;
    CodesRead& operator=(const CodesRead&) = delete;
    const CodeGrid& grid() const { return copy_ ? *copy_ : original_->codes(); }

private:
    const Image* original_;
    std::optional<CodeGrid> copy_;
};

// Refuses (Error naming `op`) while a GIL-released operation reads the image itself: for
// setters of what C++ reads (channel names, model, codes).
void check_not_being_read(const Image& img, const char* op);

// float32 (H, W, C) and (H, W) numpy views of the image's samples and codes (uint8 for the
// paper's 3 point bits, else uint16) that keep `owner` alive and are counted as views (see
// ImageRead) for as long as they, or any array viewing them, live.
py::array_t<float> samples_view(Image& img, py::handle owner);
py::array codes_view(Image& img, py::handle owner);

// A (H, W) array of codes viewing a grid `owner` keeps alive, uint8 or uint16 as above.
py::array codes_array(CodeGrid& codes, py::handle owner);
// The point bits of codes given as an array: point_bits, else the paper's 3; uint16 codes
// (which only more point bits need) without point_bits are refused rather than guessed.
int given_point_bits(const py::object& codes, std::optional<int> point_bits);
// Codes from an integer array of shape (h, w), checked against p point bits (spec section
// 2a): a value with bits above 2p+1 is refused naming its row and column.
CodeGrid codes_from_array(const py::array& raw, py::ssize_t h, py::ssize_t w, int point_bits, const char* op);

}  // namespace bixels::python
