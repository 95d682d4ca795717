// bixels._core: resize.
#include "bindings.hpp"

namespace bixels::python {

void bind_resize(py::module_& m) { (void)m; }

}  // namespace bixels::python
