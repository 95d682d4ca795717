// bixels._core: warp.
#include "bindings.hpp"

namespace bixels::python {

void bind_warp(py::module_& m) { (void)m; }

}  // namespace bixels::python
