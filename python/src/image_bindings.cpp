// BixelImage: the C++ bixels::Image with numpy arrays in and out, and evaluation.
#include <cmath>
#include <optional>
#include <vector>
#include <string>

#include <pybind11/stl.h>

#include "bindings.hpp"
#include "bixels/boundary_stats.hpp"
#include "bixels/error.hpp"
#include "bixels/evaluate.hpp"

namespace bixels::python {

namespace {

// Samples: any real number array of shape (H, W) or (H, W, C), converted to float32.
void check_samples(const py::array& raw, const char* what) {
    require_kind(raw, "fiu", what, "real numbers (float32 preferred)");
    if (raw.ndim() != 2 && raw.ndim() != 3)
        throw Error(std::string(what) + " must have shape (H, W) or (H, W, C), got " + shape_text(raw));
}

// Copies an array into a vector of T as numpy converts it (np.copyto, unsafe casting), without a
// converted temporary beside the copy. Out of memory: MemoryError naming op, what and the size.
template <class T>
std::vector<T> copied_as(const py::array& raw, const char* op, const char* what) {
    std::vector<T> out;
    try {
        out.resize(std::size_t(raw.size()));
    } catch (const std::bad_alloc&) {
        conversion_out_of_memory(raw, py::dtype::of<T>(), op, what);
    }
    if (out.empty()) return out;
    std::vector<py::ssize_t> strides(std::size_t(raw.ndim()));
    py::ssize_t step = sizeof(T);
    for (py::ssize_t i = raw.ndim() - 1; i >= 0; --i) {
        strides[std::size_t(i)] = step;
        step *= raw.shape(i);
    }
    const py::capsule no_owner(out.data(), [](void*) {});  // the vector outlives the view
    py::array_t<T> view(std::vector<py::ssize_t>(raw.shape(), raw.shape() + raw.ndim()), strides, out.data(),
                        no_owner);
    try {
        py::module_::import("numpy").attr("copyto")(view, raw, py::arg("casting") = "unsafe");
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_MemoryError)) throw;
        conversion_out_of_memory(raw, py::dtype::of<T>(), op, what);
    }
    return out;
}

}  // namespace

int given_point_bits(const py::object& codes, std::optional<int> point_bits) {
    if (point_bits) return *point_bits;
    if (!codes.is_none() && as_array(codes, "codes").dtype().is(py::dtype::of<std::uint16_t>()))
        throw Error("codes of dtype uint16 have more than the paper's " + std::to_string(Code::kPaperPointBits) +
                    " point bits: say how many with point_bits= (" + std::to_string(Code::kPaperPointBits + 1) +
                    " to " + std::to_string(Code::kMaxPointBits) + "; a Rasterized's or BixelImage's .point_bits)");
    return Code::kPaperPointBits;
}

CodeGrid codes_from_array(const py::array& raw, py::ssize_t h, py::ssize_t w, int point_bits, const char* op) {
    require_kind(raw, "iu", "codes", "integers (uint8 for 3 point bits, uint16 for more, preferred)");
    if (raw.ndim() != 2 || raw.shape(0) != h || raw.shape(1) != w)
        throw Error("codes must have shape (" + std::to_string(h) + ", " + std::to_string(w) +
                    ") to match the samples, got " + shape_text(raw));
    CodeGrid::check_point_bits(point_bits, "point_bits");
    const bool narrow = point_bits == Code::kPaperPointBits;
    const py::dtype stored = narrow ? py::dtype::of<std::uint8_t>() : py::dtype::of<std::uint16_t>();
    try {
        // Copies, which another thread cannot change between the check and the use; the
        // stored type itself needs no wider one.
        if (narrow && raw.dtype().is(stored))
            return CodeGrid(int(w), int(h), copied_as<std::uint8_t>(raw, op, "codes"));
        if (!narrow && raw.dtype().is(stored)) {
            std::vector<std::uint16_t> words = copied_as<std::uint16_t>(raw, op, "codes");
            return CodeGrid(int(w), int(h), point_bits, std::move(words));  // checks the values' bits
        }
        const std::vector<long long> wide = copied_as<long long>(raw, op, "codes");
        for (std::size_t k = 0; k < wide.size(); ++k)
            if (wide[k] < 0 || wide[k] >= std::int64_t(Code::value_limit(Code::kMaxPointBits)))
                throw Error("codes must lie in 0-" + std::to_string(Code::value_limit(point_bits) - 1) + " with " +
                            std::to_string(point_bits) + " point bits, found " + std::to_string(wide[k]) +
                            " at column " + std::to_string(k % std::size_t(w)) + ", row " +
                            std::to_string(k / std::size_t(w)));
        // The grid checks the bits above 2p+1 (and stores bytes for p = 3).
        return CodeGrid(int(w), int(h), point_bits, std::vector<std::uint16_t>(wide.begin(), wide.end()));
    } catch (const std::bad_alloc&) {
        conversion_out_of_memory(raw, stored, op, "codes");
    }
}

Image image_from_arrays(const py::object& samples_in, const py::object& codes_in,
                 const py::object& channel_names, const std::string& model, int point_bits, const char* op,
                 const char* what) {
    const py::array samples = as_array(samples_in, what);
    check_samples(samples, what);
    const py::ssize_t h = samples.shape(0), w = samples.shape(1);
    const py::ssize_t c = samples.ndim() == 3 ? samples.shape(2) : 1;
    if (h > INT32_MAX || w > INT32_MAX || c > INT32_MAX) throw Error(std::string(what) + " are too large");
    std::vector<float> s = copied_as<float>(samples, op, what);
    std::optional<Image> made;
    try {
        CodeGrid codes = codes_in.is_none() ? CodeGrid(int(w), int(h), point_bits)
                                            : codes_from_array(as_array(codes_in, "codes"), h, w, point_bits, op);
        made.emplace(int(w), int(h), int(c), std::move(s), std::move(codes));
    } catch (const std::bad_alloc&) {
        throw OutOfMemory(std::string(op) + ": not enough memory for the codes of " + std::to_string(w) + " x " +
                          std::to_string(h) + " samples (" + bytes_text(2.0 * double(w) * double(h)) + ")");
    }
    Image& img = *made;
    if (!channel_names.is_none()) img.set_channel_names(channel_names.cast<std::vector<std::string>>());
    img.set_model(parse_model(model));
    return std::move(img);
}

namespace {

// Points: (..., 2) float64; the leading shape carries over to the result.
py::array_t<float> evaluate_points(const Image& img, const py::object& points_in, int threads,
                                   bool bilinear) {
    const char* op = bilinear ? "evaluate_bilinear" : "evaluate";
    const py::array raw = as_array(points_in, "points");
    require_kind(raw, "fiu", "points", "real numbers");
    if (raw.ndim() < 1 || raw.shape(raw.ndim() - 1) != 2)
        throw Error("points must have shape (N, 2) of (x, y) sample coordinates, got " +
                    shape_text(raw));
    const auto points = converted<double>(raw, op, "points", Copy::always);
    std::vector<py::ssize_t> shape(points.shape(), points.shape() + points.ndim() - 1);
    shape.push_back(img.channels());
    py::array_t<float> out;
    try {
        out = py::array_t<float>(shape);
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_MemoryError)) throw;
        PyErr_Clear();
        throw OutOfMemory(std::string(op) + ": not enough memory for the values (" +
                          bytes_text(double(points.size() / 2) * img.channels() * 4.0) + ")");
    }
    const std::size_t n = std::size_t(points.size() / 2);
    const double* p = points.data();
    float* o = out.mutable_data();
    const ImageRead read(img, op);
    const Image& source = read.image();
    {
        py::gil_scoped_release release;
        if (bilinear) {
            const std::size_t C = std::size_t(img.channels());
            for (std::size_t i = 0; i < n; ++i) evaluate_bilinear(source, p[2 * i], p[2 * i + 1], o + i * C);
        } else {
            evaluate(source, p, n, o, threads);
        }
    }
    return out;
}

}  // namespace

void bind_image(py::module_& m) {
    // The code's constants (spec sections 2 and 2a), for bixels.codes.
    m.attr("PAPER_POINT_BITS") = Code::kPaperPointBits;
    m.attr("MIN_POINT_BITS") = Code::kMinPointBits;
    m.attr("MAX_POINT_BITS") = Code::kMaxPointBits;

    py::class_<Image>(m, "BixelImage", R"doc(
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
)doc")
        .def(py::init([](const py::object& samples, const py::object& codes, const py::object& channel_names,
                         const std::string& model, std::optional<int> point_bits) {
                 return image_from_arrays(samples, codes, channel_names, model, given_point_bits(codes, point_bits));
             }),
             py::arg("samples"), py::arg("codes") = py::none(), py::arg("channel_names") = py::none(),
             py::arg("model") = model_name(Image().model()), py::arg("point_bits") = py::none())
        .def_property_readonly("width", &Image::width, "Number of sample columns W.")
        .def_property_readonly("height", &Image::height, "Number of sample rows H.")
        .def_property_readonly("channels", &Image::channels, "Number of channels C.")
        .def_property_readonly(
            "samples", [](py::object self) { return samples_view(self.cast<Image&>(), self); },
            "The samples as a float32 (H, W, C) array viewing the image's memory.")
        .def_property_readonly(
            "codes", [](py::object self) { return codes_view(self.cast<Image&>(), self); },
            "The codes as a (H, W) array viewing the image's memory: uint8 with 3 point bits, else uint16.")
        .def_property_readonly("point_bits", &Image::point_bits,
                               "Point bits p of the codes (spec section 2a): points on a 2^p grid per sample.")
        .def_property(
            "channel_names", [](const Image& img) { return img.channel_names(); },
            [](Image& img, std::vector<std::string> names) {
                check_not_being_read(img, "channel_names");
                img.set_channel_names(std::move(names));
            },
            "Channel names, used when writing files.")
        .def_property(
            "model", [](const Image& img) { return model_name(img.model()); },
            [](Image& img, const std::string& name) {
                check_not_being_read(img, "model");
                img.set_model(parse_model(name));
            },
            "The display model the samples are for, \"area\" or \"paper\" (spec section 6).")
        .def("has_boundaries", &Image::has_boundaries, "True when some sample edge is cut.")
        .def("boundary_stats",
             [](const Image& img) {
                 const CodesRead read(img, "boundary_stats");
                 const BoundaryStats s = boundary_stats(read.grid());
                 py::dict d;
                 d["tiles"] = s.tiles;
                 d["points"] = s.points;
                 d["segments"] = s.segments;
                 d["junctions"] = s.junctions;
                 d["dangling_ends"] = s.dangling_ends;
                 d["edge_exits"] = s.edge_exits;
                 d["closed_loops"] = s.closed_loops;
                 d["tile_share"] = s.tile_share();
                 return d;
             },
             R"doc(
Counts describing the boundary graph, as a dict: tiles; points (tiles holding a boundary
point); segments (cut sample edges); junctions (points with 3-4 segments); dangling_ends
(points with one segment); edge_exits (segments leaving at the image edge); closed_loops
(independent cycles); tile_share (points / tiles).
)doc")
        .def("evaluate",
             [](const Image& img, const py::object& points, int threads) {
                 return evaluate_points(img, points, threads, false);
             },
             py::arg("points"), py::arg("threads") = 0, R"doc(
Values of the image at points (..., 2) of (x, y) sample coordinates, as float32 (..., C).
Sample (x, y) sits at (x, y), y down; points outside the samples take the value at the
nearest point of the sample rectangle; NaN coordinates give NaN. threads: 0 = all cores.
)doc")
        .def("evaluate_bilinear",
             [](const Image& img, const py::object& points) {
                 return evaluate_points(img, points, 1, true);
             },
             py::arg("points"),
             "Values as if no side were cut: plain bilinear interpolation of the samples.")
        .def("patch_at",
             [](const Image& img, double x, double y) {
                 PatchMatrix m;
                 Region r;
                 const ImageRead read(img, "patch_at");
                 const TilePoint t = patch_at(read.image(), x, y, m, &r);
                 py::array_t<double> coeff({4, 4, 4});
                 auto c = coeff.mutable_unchecked<3>();
                 for (int n = 0; n < kNeighbourhood; ++n)
                     for (int b = 0; b < 4; ++b) c(n >> 2, n & 3, b) = m.coeff[n][b];
                 py::dict d;
                 d["tile"] = py::make_tuple(t.tx, t.ty);
                 d["local"] = py::make_tuple(t.dx, t.dy);
                 d["corners"] = r.corners;
                 d["dangling_side"] = r.dangling ? py::object(py::int_(r.side)) : py::object(py::none());
                 d["dangling_corner"] = r.dangling ? py::object(py::int_(r.corner)) : py::object(py::none());
                 d["coefficients"] = coeff;
                 return d;
             },
             py::arg("x"), py::arg("y"), R"doc(
The patch evaluate uses at point (x, y), for inspection and tests. Returns a dict:
tile (tx, ty); local (dx, dy); corners, a bit mask of the tile corners the region holds
(A=1, B=2, C=4, D=8); dangling_side and dangling_corner (0-3 for AB/BC/CD/DA and A/B/C/D)
in the near half of a tile with one cut side, else None; coefficients, float64 (4, 4, 4):
[oy + 1, ox + 1, :] are the coefficients of [1, dx, dy, dx*dy] weighting the sample at
offset (ox, oy) from the tile origin, so the value is the sum of sample * (coeff . basis).
)doc")
        .def("canonicalize_codes",
             [](Image& img) {
                 check_not_being_read(img, "canonicalize_codes");
                 img.canonicalize_codes();
             },
             R"doc(
Rewrites the codes in the form writers store: V of the last row and H of the last column
set, i and j zero where no tile uses them. Evaluation is unchanged.
)doc")
        .def("copy", [](const Image& img) { return Image(img); }, "A deep copy.")
        .def("__copy__", [](const Image& img) { return Image(img); })
        .def("__deepcopy__", [](const Image& img, py::dict) { return Image(img); }, py::arg("memo"))
        .def("__repr__", [](const Image& img) {
            std::string names;
            for (const auto& n : img.channel_names()) names += (names.empty() ? "" : ",") + n;
            return "<BixelImage " + std::to_string(img.width()) + "x" + std::to_string(img.height()) +
                   " " + names + (img.has_boundaries() ? " with boundaries" : " no boundaries") +
                   (img.point_bits() != Code::kPaperPointBits ? ", " + std::to_string(img.point_bits()) + " point bits>"
                                                              : ">");
        });
}

}  // namespace bixels::python
