// Shared declarations of the bixels._core binding files: one file per concept, each
// adding its part to the module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "bixels/image.hpp"

namespace bixels::python {

namespace py = pybind11;

void bind_image(py::module_& m);
void bind_io(py::module_& m);
void bind_render(py::module_& m);
void bind_boundaries(py::module_& m);

// A float32 (H, W, C) numpy view of the image's samples that keeps `owner` alive.
py::array_t<float> samples_view(Image& img, py::handle owner);

}  // namespace bixels::python
