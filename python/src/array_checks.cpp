// Turning Python objects into numpy arrays for the bindings, with errors that say what was
// expected and what came.
#include <cmath>
#include <limits>
#include <string>

#include "bindings.hpp"
#include "bixels/error.hpp"

namespace bixels::python {

std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
}

py::array as_array(const py::handle& obj, const std::string& what) {
    py::array a = py::array::ensure(obj);
    if (!a) throw Error(what + " must be array-like");
    return a;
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

}  // namespace bixels::python
