// Bixel files: bixels.read, bixels.write and bixels.read_info on the C++ reader and writer.
#include <climits>
#include <filesystem>
#include <optional>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "bixels/input_file.hpp"
#include "bixels/atomic_file.hpp"
#include "bixels/error.hpp"
#include "bixels/exr_io.hpp"

namespace bixels::python {

namespace {

py::dict metadata_dict(const Metadata& metadata) {
    py::dict d;
    for (const auto& [name, value] : metadata)
        std::visit([&](const auto& v) { d[py::str(name)] = v; }, value);
    return d;
}

// str, int and float values; a Python float becomes a double attribute, so it comes back exact.
Metadata metadata_from(const py::object& attributes) {
    Metadata out;
    if (attributes.is_none()) return out;
    for (const auto& item : attributes.cast<py::dict>()) {
        const std::string name = py::str(item.first);
        const py::handle v = item.second;
        if (py::isinstance<py::bool_>(v) || !(py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v) ||
                                              py::isinstance<py::str>(v)))
            throw Error("attribute '" + name + "' must be a str, int or float, got " +
                        std::string(py::str(py::type::of(v).attr("__name__"))));
        if (py::isinstance<py::str>(v)) {
            out.emplace_back(name, v.cast<std::string>());
        } else if (py::isinstance<py::float_>(v)) {
            out.emplace_back(name, v.cast<double>());
        } else {
            const long long i = v.cast<long long>();
            if (i < INT_MIN || i > INT_MAX) throw Error("attribute '" + name + "' does not fit a 32-bit int");
            out.emplace_back(name, int(i));
        }
    }
    return out;
}

// Why a Python writer failed, for the message: an OSError's strerror, else its text.
std::string reason_of(const py::error_already_set& e) {
    if (e.matches(PyExc_OSError)) {
        const py::object strerror = e.value().attr("strerror");
        if (!strerror.is_none()) return py::str(strerror);
    }
    return py::str(e.value());
}

py::dict info_dict(const FileInfo& info) {
    py::dict d;
    d["width"] = info.width;
    d["height"] = info.height;
    d["channel_names"] = info.channel_names;
    py::list types;
    for (SampleType t : info.channel_types) types.append(t == SampleType::Half ? "half" : "float");
    d["channel_types"] = types;
    d["has_codes"] = info.has_codes;
    d["version"] = info.version;
    d["point_bits"] = info.point_bits;
    d["model"] = model_name(info.model);
    d["compression"] = info.compression;
    d["attributes"] = metadata_dict(info.metadata);
    return d;
}

}  // namespace

void bind_io(py::module_& m) {
    m.def(
        "input_file_problem", [](const std::filesystem::path& path) { return input_file_problem(path.string()); },
        py::arg("path"),
        "What keeps path from being read as an input file (missing, a folder, a FIFO or device), "
        "found without opening it; None when it can be read. The readers' one check.");
    m.def(
        "read",
        [](const std::filesystem::path& path, int threads) {
            ReadOptions opt;
            opt.threads = threads;
            py::gil_scoped_release release;
            return read(path.string(), nullptr, opt);
        },
        py::arg("path"), py::kw_only(), py::arg("threads") = ReadOptions{}.threads, R"doc(
Reads a bixel file (spec section 8) into a BixelImage. A plain OpenEXR file without a
bixel.code channel gives an image with no boundaries. Samples come back as float32 (HALF
values exactly), codes as stored. Raises BixelsFileError naming the file and the problem:
missing, not OpenEXR, truncated or corrupt, bixel:pointBits outside 3-7, bixel.code not
UINT or holding codes above what bixel:pointBits allows (255 for 3), sub-sampled
channels, a data window not starting at (0, 0), more than 2**28 samples. threads:
OpenEXR's decompression threads, 0 = all cores.
)doc");
    m.def(
        "write",
        [](const std::filesystem::path& path, const Image& img, bool half, const std::string& compression,
           const py::object& attributes, int threads) {
            WriteOptions opt;
            opt.threads = threads;
            opt.half = half;
            opt.compression = compression;
            opt.metadata = metadata_from(attributes);
            const ImageRead read(img, "write");
            py::gil_scoped_release release;
            write(path.string(), read.image(), opt);
        },
        py::arg("path"), py::arg("img"), py::arg("half") = WriteOptions{}.half,
        py::arg("compression") = WriteOptions{}.compression, py::arg("attributes") = py::none(),
        py::kw_only(), py::arg("threads") = WriteOptions{}.threads, R"doc(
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
)doc");
    m.def(
        "read_info",
        [](const std::filesystem::path& path) {
            FileInfo info;
            {
                py::gil_scoped_release release;
                info = read_info(path.string());
            }
            return info_dict(info);
        },
        py::arg("path"), R"doc(
The header of a bixel (or plain OpenEXR) file, checked as read() checks it, without
reading the pixels: a dict with width, height, channel_names, channel_types ("half" or
"float" per sample channel), has_codes, version (0 for a plain EXR), point_bits
(bixel:pointBits, 3 when absent), model, compression and attributes (the other str/int/float header attributes).
)doc");
    m.def(
        "atomic_write",
        [](const std::filesystem::path& path, const py::function& write, const std::string& what) {
            std::optional<AtomicFile> file;
            {
                py::gil_scoped_release release;
                file.emplace(path.string(), what);
            }
            try {
                write(file->temporary());
            } catch (const py::error_already_set& e) {
                if (!e.matches(PyExc_Exception)) throw;  // KeyboardInterrupt, SystemExit
                throw file->error(reason_of(e));
            }
            py::gil_scoped_release release;
            file->commit();
        },
        py::arg("path"), py::arg("write"), py::arg("what") = "file", R"doc(
Writes a file atomically with the writer bixels.write uses (C++ AtomicFile): calls
write(tmp) with the name of a new temporary beside path, then syncs it and renames it over
path; on any failure the temporary goes and the old file stays. An existing path must be
a regular file this user may write, and keeps its mode; a symbolic link is written
through (its target is replaced). Raises BixelsFileError "cannot write <what> '<path>':
<reason>".
)doc");
    m.attr("COMPRESSIONS") = py::tuple(py::cast(compression_names()));
}

}  // namespace bixels::python
