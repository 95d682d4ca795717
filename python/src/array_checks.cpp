// Turning Python objects into numpy arrays for the bindings, with errors that say what was
// expected and what came.
#include <cmath>
#include <limits>
#include <string>

#include "bindings.hpp"
#include "bixels/error.hpp"
#include "bixels/output_size.hpp"

namespace bixels::python {

namespace {

PyObject* PyArray_FromAny_(const py::handle& obj) {
    return py::detail::npy_api::get().PyArray_FromAny_(obj.ptr(), nullptr, 0, 0, py::detail::npy_api::NPY_ARRAY_ENSUREARRAY_, nullptr);
}

}  // namespace

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

std::string array_text(const py::array& a) {
    std::string s;
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? " x " : "") + std::to_string(a.shape(i));
    return (a.ndim() ? s + " " : std::string("scalar ")) + std::string(py::str(a.dtype()));
}

void conversion_out_of_memory(const py::array& a, const py::dtype& to, const std::string& op,
                              const std::string& what) {
    PyErr_Clear();
    const double bytes = double(a.size()) * double(to.itemsize());
    const std::string from = array_text(a), target = std::string(py::str(to));
    const bool same = a.dtype().is(to) || std::string(py::str(a.dtype())) == target;
    throw OutOfMemory(op + ": not enough memory to " + (same ? "copy " : "convert ") + what + " (" + from +
                      (same ? "" : " to " + target) + ", " + bytes_text(bytes) + ")");
}

py::array as_array(const py::handle& obj, const std::string& what) {
    // As np.asarray, but keeping numpy's MemoryError (ensure clears every error).
    PyObject* raw = PyArray_FromAny_(obj);
    if (!raw) {
        if (PyErr_ExceptionMatches(PyExc_MemoryError)) {
            PyErr_Clear();
            throw OutOfMemory(what + ": not enough memory to make an array of it");
        }
        PyErr_Clear();
        throw Error(what + " must be array-like");
    }
    return py::reinterpret_steal<py::array>(raw);
}

void require_kind(const py::array& a, const char* kinds, const std::string& what,
                  const char* expected) {
    if (!std::char_traits<char>::find(kinds, std::char_traits<char>::length(kinds), a.dtype().kind()))
        throw Error(what + " must hold " + expected + ", got dtype " + std::string(py::str(a.dtype())));
}

void parse_size(const py::object& size, const std::string& what, int& width, int& height) {
    const std::string got = std::string(py::repr(size));
    if (!py::isinstance<py::sequence>(size) || py::isinstance<py::str>(size) || py::len(size) != 2)
        throw Error(what + ": size must be (width, height) in samples, got " + got);
    const auto pair = size.cast<py::sequence>();
    int* out[2] = {&width, &height};
    for (int k = 0; k < 2; ++k) {
        const py::object v = pair[k];
        const bool number = !py::isinstance<py::bool_>(v) &&
                            (py::hasattr(v, "__index__") || py::isinstance<py::float_>(v));
        const double d = number ? v.cast<double>() : NAN;
        if (!(d >= 1 && d <= std::numeric_limits<int>::max() && d == std::floor(d)))
            throw Error(what + ": size must hold whole numbers of samples from 1 to " +
                        std::to_string(std::numeric_limits<int>::max()) + ", got " + got);
        *out[k] = int(d);
    }
}

py::array_t<float> output_pixels(int width, int height, int channels, const std::string& operation) {
    check_output_fits(width, height, channels, operation);
    try {
        return py::array_t<float>({py::ssize_t(height), py::ssize_t(width), py::ssize_t(channels)});
    } catch (const py::error_already_set& e) {
        if (!e.matches(PyExc_MemoryError)) throw;
        throw OutOfMemory(operation + ": not enough memory for its " + std::to_string(width) + " x " +
                          std::to_string(height) + " x " + std::to_string(channels) + " output (" +
                          bytes_text(double(width) * height * channels * 4) + ")");
    }
}

}  // namespace bixels::python
