// The bixels._core module: the C++ library's Python face. bixels/__init__.py re-exports it.
#include <cstring>
#include <new>

#include "bindings.hpp"

#include "bixels/error.hpp"

namespace bixels::python {
namespace {

PyObject* error_type = nullptr;
PyObject* file_error_type = nullptr;

// Messages may quote bytes of a file or a path that are not UTF-8: those arrive escaped
// (\xNN) rather than as a UnicodeDecodeError hiding the error.
void raise_with_message(PyObject* type, const std::exception& e) {
    const char* what = e.what();
    PyObject* message = PyUnicode_DecodeUTF8(what, Py_ssize_t(std::strlen(what)), "backslashreplace");
    PyErr_SetObject(type, message);
    Py_XDECREF(message);
}

void translate_errors(std::exception_ptr p) {
    try {
        if (p) std::rethrow_exception(p);
    } catch (const FileError& e) {
        raise_with_message(file_error_type, e);
    } catch (const Error& e) {
        raise_with_message(error_type, e);
    } catch (const OutOfMemory& e) {
        raise_with_message(PyExc_MemoryError, e);
    } catch (const std::bad_alloc&) {
        PyErr_SetString(PyExc_MemoryError, "not enough memory: an allocation failed in bixels (std::bad_alloc)");
    }
}

}  // namespace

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
    error_type = error.ptr();
    file_error_type = file_error.ptr();
    py::register_exception_translator(translate_errors);

    bind_image(m);
    bind_io(m);
    bind_render(m);
    bind_boundaries(m);
    bind_make(m);  // after RasterReport, which its report holds
    bind_svg(m);
    bind_resize(m);
    bind_warp(m);
    bind_view(m);
    bind_detect(m);
    bind_refine(m);  // after MakeReport, which its report holds
}

}  // namespace bixels::python
