// The bixels._core module: the C++ library's Python face. bixels/__init__.py re-exports it.
#include "bindings.hpp"

#include "bixels/error.hpp"

namespace bixels::python {

PYBIND11_MODULE(_core, m) {
    m.doc() = "Bixels: picture samples with sharp embedded boundaries (C++ core).";
    m.attr("__version__") = BIXELS_VERSION;

    // C++ errors arrive as these; both are ValueErrors, file errors also OSErrors.
    // Translators registered later are tried first, so the subclass comes second.
    auto& error = py::register_exception<Error>(m, "BixelsError", PyExc_ValueError);
    error.doc() = "Raised when a bixels operation cannot do what it was asked.";
    auto& file_error = py::register_exception<FileError>(
        m, "BixelsFileError", py::make_tuple(error, py::handle(PyExc_OSError)));
    file_error.doc() = "Raised when a file cannot be read or written; the message names it.";

    bind_image(m);
    bind_io(m);
    bind_render(m);
    bind_boundaries(m);
    bind_resize(m);
    bind_warp(m);
}

}  // namespace bixels::python
