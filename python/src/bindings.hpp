// Shared declarations of the bixels._core binding files: one file per concept, each
// adding its part to the module.
#pragma once

#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bixels/image.hpp"

namespace bixels::python {

namespace py = pybind11;

void bind_image(py::module_& m);
void bind_io(py::module_& m);
void bind_render(py::module_& m);
void bind_boundaries(py::module_& m);
void bind_resize(py::module_& m);
void bind_warp(py::module_& m);

// np.asarray for the bindings: anything array-like, else an Error naming `what`.
py::array as_array(const py::handle& obj, const std::string& what);
// Throws an Error unless the array's dtype kind is one of `kinds` (numpy's letters, e.g.
// "fiu" for real numbers): "<what> must hold <expected>, got dtype ...".
void require_kind(const py::array& a, const char* kinds, const std::string& what, const char* expected);
// "(H, W, C)": an array's shape as numpy prints it.
std::string shape_text(const py::array& a);

// A float32 (H, W, C) numpy view of the image's samples that keeps `owner` alive.
py::array_t<float> samples_view(Image& img, py::handle owner);

}  // namespace bixels::python
