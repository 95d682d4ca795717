// Python transforms (affine matrices, callables, displacement fields) as coordinate maps.
#include <cmath>
#include <string>

#include "bindings.hpp"
#include "bixels/error.hpp"

namespace bixels::python {
namespace {

std::unique_ptr<CoordinateMap> callable_map(const py::object& f) {
    // The callable runs under the GIL, so the map is not thread-safe: callers batch points.
    auto call = [f](double* xy, std::size_t n) {
        py::gil_scoped_acquire gil;
        py::array_t<double> x{py::ssize_t(n)}, y{py::ssize_t(n)};
        auto xs = x.mutable_unchecked<1>();
        auto ys = y.mutable_unchecked<1>();
        for (std::size_t i = 0; i < n; ++i) {
            xs(py::ssize_t(i)) = xy[2 * i];
            ys(py::ssize_t(i)) = xy[2 * i + 1];
        }
        py::object result = f(x, y);
        if (!py::isinstance<py::sequence>(result) || py::len(result) != 2)
            throw Error("transform: the callable must return two arrays (x, y) of source coordinates");
        const auto pair = result.cast<py::sequence>();
        for (int k = 0; k < 2; ++k) {
            py::array a = as_array(pair[k], "transform: the callable's result");
            require_kind(a, "fiu", "transform: the callable's result", "real numbers");
            const auto values = converted<double>(a, "transform", "the callable's result");
            if (std::size_t(values.size()) != n)
                throw Error("transform: the callable returned " + std::to_string(values.size()) +
                            " coordinates for " + std::to_string(n) + " points");
            const double* v = values.data();
            for (std::size_t i = 0; i < n; ++i) xy[2 * i + k] = v[i];
        }
    };
    return std::make_unique<FunctionMap>(call, false);
}

}  // namespace

Transform to_transform(const py::object& transform) {
    Transform t;
    if (PyCallable_Check(transform.ptr()) && !py::isinstance<py::array>(transform)) {
        t.inverse = callable_map(transform);
        return t;
    }
    py::array a = as_array(transform, "transform");
    require_kind(a, "fiu", "transform", "real numbers");
    const auto values = converted<double>(a, "transform", "the transform");
    if (a.ndim() == 2 && a.shape(0) == 2 && a.shape(1) == 3) {
        std::array<double, 6> m;
        for (int i = 0; i < 6; ++i) m[i] = values.data()[i];
        auto forward = std::make_unique<AffineMap>(m);
        t.inverse = std::make_unique<AffineMap>(forward->inverse());
        t.forward = std::move(forward);
        return t;
    }
    if (a.ndim() == 3 && a.shape(2) == 2) {
        t.field_width = int(a.shape(1));
        t.field_height = int(a.shape(0));
        t.inverse = std::make_unique<DisplacementMap>(
            t.field_width, t.field_height,
            std::vector<double>(values.data(), values.data() + values.size()));
        return t;
    }
    throw Error("transform must be a (2, 3) affine matrix, a callable f(x, y) -> (xs, ys) or an "
                "(H, W, 2) displacement field, got an array of shape " + shape_text(a));
}

}  // namespace bixels::python
