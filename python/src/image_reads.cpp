// Keeping C++ off image buffers Python writes (bindings.hpp, ImageRead): the numpy views of
// an image's buffers are counted, and work that reads an image while one lives reads a copy.
#include <new>
#include <string>
#include <unordered_map>

#include "bindings.hpp"
#include "bixels/error.hpp"

namespace bixels::python {

namespace {

// Per image with views or readers. Touched with the GIL held only.
struct Uses {
    long views = 0;    // numpy views of its buffers alive (each view of those keeps one alive)
    long readers = 0;  // operations reading the image itself, perhaps with the GIL released
    const char* reader = "";
};

std::unordered_map<const Image*, Uses>& uses() {
    static auto* table = new std::unordered_map<const Image*, Uses>;  // kept past interpreter exit
    return *table;
}

void forget_if_unused(const Image* img) {
    auto it = uses().find(img);
    if (it != uses().end() && it->second.views == 0 && it->second.readers == 0) uses().erase(it);
}

bool has_views(const Image& img) {
    auto it = uses().find(&img);
    return it != uses().end() && it->second.views > 0;
}

void start_reading(const Image& img, const char* op) {
    Uses& u = uses()[&img];
    ++u.readers;
    u.reader = op;
}

void stop_reading(const Image* img) {
    auto it = uses().find(img);
    if (it == uses().end()) return;
    --it->second.readers;
    forget_if_unused(img);
}

// The base of a view: owns a reference to the image's Python object and one count of its views.
struct ViewToken {
    const Image* img;
    PyObject* owner;
};

py::capsule view_base(const Image& img, py::handle owner) {
    auto* token = new ViewToken{&img, owner.inc_ref().ptr()};
    ++uses()[&img].views;
    return py::capsule(token, [](void* p) {  // called with the GIL held, when the last view goes
        auto* t = static_cast<ViewToken*>(p);
        auto it = uses().find(t->img);
        if (it != uses().end()) --it->second.views;
        forget_if_unused(t->img);
        Py_DECREF(t->owner);
        delete t;
    });
}

// A view taken while an operation reads the image itself is read-only: writes through it
// would race with that operation.
template <class Array>
Array finish_view(Array view, const Image& img) {
    auto it = uses().find(&img);
    if (it != uses().end() && it->second.readers > 0)
        py::detail::array_proxy(view.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
    return view;
}

}  // namespace

ImageRead::ImageRead(const Image& img, const char* op) : original_(&img) {
    if (has_views(img)) {
        try {
            copy_.emplace(img);
        } catch (const std::bad_alloc&) {
            throw OutOfMemory(std::string(op) + ": not enough memory to copy the image (" +
                              std::to_string(img.width()) + " x " + std::to_string(img.height()) + " x " +
                              std::to_string(img.channels()) + " samples, " +
                              bytes_text(double(img.sample_count()) * (4.0 * img.channels() + img.codes().bytes_per_code())) +
                              "), which is read from a copy while numpy views of its samples or codes "
                              "(img.samples, img.codes) live; delete those to work without a copy");
        }
    } else {
        start_reading(img, op);
    }
}

ImageRead::~ImageRead() {
    if (!copy_) stop_reading(original_);
}

CodesRead::CodesRead(const Image& img, const char* op) : original_(&img) {
    if (has_views(img)) {
        try {
            copy_.emplace(img.codes());
        } catch (const std::bad_alloc&) {
            throw OutOfMemory(std::string(op) + ": not enough memory to copy the image's codes (" +
                              bytes_text(double(img.sample_count() * img.codes().bytes_per_code())) + ")");
        }
    } else {
        start_reading(img, op);
    }
}

CodesRead::~CodesRead() {
    if (!copy_) stop_reading(original_);
}

void check_not_being_read(const Image& img, const char* op) {
    auto it = uses().find(&img);
    if (it != uses().end() && it->second.readers > 0)
        throw Error(std::string(op) + ": the image is being read by " + it->second.reader +
                    "; change it once that returns, or change a copy (img.copy())");
}

py::array_t<float> samples_view(Image& img, py::handle owner) {
    const py::ssize_t C = img.channels();
    return finish_view(py::array_t<float>({py::ssize_t(img.height()), py::ssize_t(img.width()), C},
                                          {py::ssize_t(img.width()) * C * 4, C * 4, py::ssize_t(4)},
                                          img.samples(), view_base(img, owner)),
                       img);
}

py::array codes_array(CodeGrid& codes, py::handle owner) {
    const py::ssize_t h = codes.height(), w = codes.width(), item = py::ssize_t(codes.bytes_per_code());
    const py::dtype type = codes.narrow() ? py::dtype::of<std::uint8_t>() : py::dtype::of<std::uint16_t>();
    return py::array(type, {h, w}, {w * item, item}, codes.data(), owner);
}

py::array codes_view(Image& img, py::handle owner) {
    return finish_view(codes_array(img.codes(), view_base(img, owner)), img);
}

}  // namespace bixels::python
