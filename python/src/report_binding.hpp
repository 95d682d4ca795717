// Reports as Python classes, one convention for all: every field read-only, as_dict() (a
// report inside one as a dict too) and a repr, all from one list of fields.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

namespace bixels::python {

namespace py = pybind11;

template <class Report>
class ReportBinding {
public:
    ReportBinding(py::module_& m, const char* name, const char* doc)
        : cls_(m, name, doc), name_(name), fields_(std::make_shared<Fields>()) {}
    // Adds as_dict and __repr__ over the fields given so far: call once, last.
    void finish() {
        const std::shared_ptr<Fields> fields = fields_;
        cls_.def(
            "as_dict",
            [fields](const Report& r) {
                py::dict d;
                for (const auto& [name, get] : *fields) {
                    py::object value = get(r);
                    d[name.c_str()] = py::hasattr(value, "as_dict") ? value.attr("as_dict")() : value;
                }
                return d;
            },
            "The report's fields as a dict.");
        cls_.def("__repr__", [fields, name = name_](const Report& r) {
            std::string text = "<" + name;
            for (const auto& [field, get] : *fields) text += " " + field + "=" + py::repr(get(r)).template cast<std::string>();
            return text + ">";
        });
    }
    // A field of the C++ report, under its own name.
    template <class T>
    ReportBinding& field(const char* name, T Report::*member, const char* doc = "") {
        cls_.def_readonly(name, member, doc);
        fields_->emplace_back(name, [member](const Report& r) { return py::cast(r.*member); });
        return *this;
    }
    // A value computed from the report (a name rather than an enum, a count of a list).
    template <class F>
    ReportBinding& computed(const char* name, F get, const char* doc = "") {
        cls_.def_property_readonly(name, get, doc);
        fields_->emplace_back(name, [get](const Report& r) { return py::cast(get(r)); });
        return *this;
    }

private:
    using Fields = std::vector<std::pair<std::string, std::function<py::object(const Report&)>>>;
    py::class_<Report> cls_;
    std::string name_;
    std::shared_ptr<Fields> fields_;
};

}  // namespace bixels::python
