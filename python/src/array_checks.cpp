// Turning Python objects into numpy arrays for the bindings, with errors that say what was
// expected and what came.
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

}  // namespace bixels::python
