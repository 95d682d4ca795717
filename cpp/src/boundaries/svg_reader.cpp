// Reading boundaries from SVG drawings (bixels/svg_reader.hpp): the one SVG reader, behind
// bixels.svg in Python and bixel:boundaries in the OpenImageIO plugin, in three parts:
// svg_document checks the XML first, with messages naming the element and its line; this
// file walks it with SVG++ into shapes made of segments; svg_geometry flattens those into
// polylines within kSvgChordTolerance. All under the header's work limits.
//
// Library: SVG++ (Debian libsvgpp-dev, header-only, Boost) over libxml2. SVG++ parses what
// is tedious and easy to get subtly wrong by hand - path data, transform lists, lengths
// with units, viewBox with preserveAspectRatio, basic shapes as path commands - and hands
// us absolute path events; we keep only the flattening.
// librsvg was not an option: it renders, and gives no geometry.
#include "bixels/svg_reader.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <type_traits>

#include "boundaries/svg_document.hpp"  // libxml2's types, before SVG++'s policy for them
#include "boundaries/svg_geometry.hpp"

// Lets SVG++ attach the offending XML element to its exceptions, for the line number.
#define SVGPP_INTERCEPT_EXCEPTIONS
#include <svgpp/policy/xml/libxml2.hpp>
#include <svgpp/svgpp.hpp>

#include "bixels/error.hpp"

namespace bixels {

namespace {

using namespace svg;

// Lengths as CSS converts them: 96 pixels an inch, 2.54 cm an inch. Percentages follow SVG:
// of the viewport's width, height, or (radii) normalised diagonal.
class Lengths : public svgpp::factory::length::unitless<double, double, svgpp::tag::length_units::in> {
public:
    using Base = svgpp::factory::length::unitless<double, double, svgpp::tag::length_units::in>;
    using Base::create_length;
    Lengths() {  // 96 pixels an inch is the base's default
        set_em_coefficient(16);  // CSS's default font size
        set_ex_coefficient(8);
    }
    double create_length(double number, svgpp::tag::length_units::mm) const { return number * 96 / 25.4; }
    double create_length(double number, svgpp::tag::length_units::cm) const { return number * 96 / 2.54; }
};

struct Shape {
    std::string tag, id;
    Matrix matrix;
    std::vector<Segment> segments;
};

// The tag of a shape element, null for the others.
template <class ElementTag>
constexpr const char* shape_tag() {
    namespace element = svgpp::tag::element;
    if constexpr (std::is_same_v<ElementTag, element::path>) return "path";
    else if constexpr (std::is_same_v<ElementTag, element::rect>) return "rect";
    else if constexpr (std::is_same_v<ElementTag, element::circle>) return "circle";
    else if constexpr (std::is_same_v<ElementTag, element::ellipse>) return "ellipse";
    else if constexpr (std::is_same_v<ElementTag, element::line>) return "line";
    else if constexpr (std::is_same_v<ElementTag, element::polyline>) return "polyline";
    else if constexpr (std::is_same_v<ElementTag, element::polygon>) return "polygon";
    else return nullptr;
}

class Collector {
public:
    using length_factory_type = Lengths;

    // The root <svg> is the traversal's own context: it gets no on_enter_element.
    Collector(int width, int height) : frames_(1) { lengths_.set_viewport_size(width, height); }

    const Lengths& length_factory() const { return lengths_; }
    std::vector<Shape>& shapes() { return shapes_; }
    // The root <svg>'s viewport size, in pixels (zero until known).
    double root_width = 0, root_height = 0;

    template <class ElementTag>
    void on_enter_element(ElementTag) {
        frames_.push_back(frames_.back());
        frames_.back().shape = -1;
        if (const char* tag = shape_tag<ElementTag>()) {
            frames_.back().shape = int(shapes_.size());
            shapes_.push_back(Shape{tag, "", Matrix{}, {}});
        }
    }
    void on_exit_element() {
        const Frame& frame = frames_.back();
        if (frame.shape >= 0) {
            Shape& shape = shapes_[std::size_t(frame.shape)];
            shape.matrix = frame.matrix;  // the shape's own transform arrives with its attributes
            if (frame.hidden) shape.segments.clear();
        }
        frames_.pop_back();
    }

    // display="none" (or in a style) hides the element and what it holds.
    void set(svgpp::tag::attribute::display, svgpp::tag::value::none) { frames_.back().hidden = true; }
    template <class Value>
    void set(svgpp::tag::attribute::display, Value) {}

    template <class Range>
    void set(svgpp::tag::attribute::id, const Range& value) {
        if (Shape* s = shape()) s->id.assign(boost::begin(value), boost::end(value));
    }

    void transform_matrix(const boost::array<double, 6>& m) {
        frames_.back().matrix = frames_.back().matrix.then_local(Matrix{m[0], m[1], m[2], m[3], m[4], m[5]});
    }
    void transform_translate(double tx, double ty) { transform_matrix({1, 0, 0, 1, tx, ty}); }
    void transform_scale(double sx, double sy) { transform_matrix({sx, 0, 0, sy, 0, 0}); }

    void set_viewport(double, double, double width, double height) {
        if (frames_.size() == 1) {
            root_width = width;
            root_height = height;
        }
    }
    // Percentages inside a viewBox are of its size.
    void set_viewbox_size(double width, double height) { lengths_.set_viewport_size(width, height); }
    void get_reference_viewport_size(double&, double&) {}
    void disable_rendering() { frames_.back().hidden = true; }

    void path_move_to(double x, double y, svgpp::tag::coordinate::absolute) {
        add(Segment::Move, {Point{x, y}});
        start_ = cursor_ = {x, y};
    }
    void path_line_to(double x, double y, svgpp::tag::coordinate::absolute) {
        add(Segment::Line, {Point{x, y}});
        cursor_ = {x, y};
    }
    void path_quadratic_bezier_to(double x1, double y1, double x, double y, svgpp::tag::coordinate::absolute) {
        add(Segment::Quadratic, {cursor_, Point{x1, y1}, Point{x, y}});
        cursor_ = {x, y};
    }
    void path_cubic_bezier_to(double x1, double y1, double x2, double y2, double x, double y,
                              svgpp::tag::coordinate::absolute) {
        add(Segment::Cubic, {cursor_, Point{x1, y1}, Point{x2, y2}, Point{x, y}});
        cursor_ = {x, y};
    }
    void path_elliptical_arc_to(double rx, double ry, double rotation, bool large, bool sweep, double x, double y,
                                svgpp::tag::coordinate::absolute) {
        const Point end{x, y};
        if (const std::optional<Arc> arc = center_arc(cursor_, end, rx, ry, rotation, large, sweep)) {
            Segment seg{Segment::EllipticalArc, {cursor_, end}, *arc};
            if (Shape* s = shape()) s->segments.push_back(seg);
        } else {
            add(Segment::Line, {end});
        }
        cursor_ = end;
    }
    void path_close_subpath() {
        add(Segment::Close, {});
        cursor_ = start_;
    }
    void path_exit() {}

    // Circles and ellipses as four quarter arcs from (cx + rx, cy),
    // turning the other way where the transform flips one axis.
    void set_circle(double cx, double cy, double r) { set_ellipse(cx, cy, r, r); }
    void set_ellipse(double cx, double cy, double rx, double ry) {
        Shape* s = shape();
        if (!s) return;
        const Matrix& m = frames_.back().matrix;
        Arc arc{{cx, cy}, rx, ry, 0, 0, 2 * kPi / 4};
        if (m.a * m.d < 0) arc.sweep = -arc.sweep;
        s->segments.push_back(Segment{Segment::Move, {arc.at(0)}, {}});
        double t = 0;
        for (int k = 0; k < 4; ++k, t += arc.sweep) {
            Arc quarter = arc;
            quarter.start_angle = t;
            s->segments.push_back(Segment{Segment::EllipticalArc, {arc.at(t), arc.at(t + arc.sweep)}, quarter});
        }
        s->segments.push_back(Segment{Segment::Close, {}, {}});
    }

private:
    struct Frame {
        Matrix matrix;
        int shape = -1;  // index into shapes_ while in a shape element
        bool hidden = false;
    };

    Shape* shape() { return frames_.back().shape < 0 ? nullptr : &shapes_[std::size_t(frames_.back().shape)]; }
    void add(Segment::Kind kind, std::initializer_list<Point> points) {
        Shape* s = shape();
        if (!s) return;
        Segment seg{kind, {}, {}};
        std::copy(points.begin(), points.end(), seg.points.begin());
        s->segments.push_back(seg);
    }

    Lengths lengths_;
    std::vector<Frame> frames_;
    std::vector<Shape> shapes_;
    Point cursor_, start_;
};

// Unknown elements and attributes (editors' metadata, styling) are no boundaries: overlooked.
struct Tolerant : svgpp::policy::error::raise_exception<Collector> {
    template <class XMLElement, class Name>
    static bool unknown_element(const Collector&, const XMLElement&, const Name&) { return true; }
    template <class XMLAttribute, class Name, class Namespace>
    static bool unknown_attribute(const Collector&, const XMLAttribute&, const Name&, Namespace,
                                  svgpp::tag::source::attribute) {
        return true;
    }
    template <class XMLAttribute, class Name>
    static bool unknown_attribute(const Collector&, const XMLAttribute&, const Name&, svgpp::tag::source::css) {
        return true;
    }
};

struct Shapes {
    using convert_to_path = boost::mpl::set4<svgpp::tag::element::rect, svgpp::tag::element::line,
                                             svgpp::tag::element::polyline, svgpp::tag::element::polygon>;
    using collect_attributes = boost::mpl::set2<svgpp::tag::element::circle, svgpp::tag::element::ellipse>;
    static const bool convert_only_rounded_rect_to_path = false;
};

using ProcessedElements =
    boost::mpl::set<svgpp::tag::element::svg, svgpp::tag::element::g, svgpp::tag::element::a,
                    svgpp::tag::element::switch_, svgpp::tag::element::path,
                    svgpp::tag::element::rect, svgpp::tag::element::circle, svgpp::tag::element::ellipse,
                    svgpp::tag::element::line, svgpp::tag::element::polyline, svgpp::tag::element::polygon>::type;

using ProcessedAttributes = boost::mpl::fold<
    boost::mpl::protect<boost::mpl::joint_view<svgpp::traits::shapes_attributes_by_element,
                                               svgpp::traits::viewport_attributes>>,
    boost::mpl::set<svgpp::tag::attribute::transform, svgpp::tag::attribute::id,
                    svgpp::tag::attribute::display>::type,
    boost::mpl::insert<boost::mpl::_1, boost::mpl::_2>>::type;

using Traversal = svgpp::document_traversal<
    svgpp::processed_elements<ProcessedElements>, svgpp::processed_attributes<ProcessedAttributes>,
    svgpp::viewport_policy<svgpp::policy::viewport::as_transform>, svgpp::basic_shapes_policy<Shapes>,
    svgpp::path_policy<svgpp::policy::path::no_shorthands>, svgpp::error_policy<Tolerant>,
    svgpp::length_policy<svgpp::policy::length::forward_to_method<Collector>>>;

std::string shape_label(const Shape& shape) {
    return "<" + shape.tag + (shape.id.empty() ? "" : " id='" + shape.id + "'") + ">";
}

std::vector<Polyline> read_polylines(const std::string& path, int width, int height, std::optional<double> scale,
                                     const SvgLimits& limits) {
    if (width < 1 || height < 1) throw Error("read_svg needs a positive image size");
    const XmlDocument xml = parse_document(path, read_file(path), limits);
    xmlNode* root = xmlDocGetRootElement(xml.doc.get());

    Collector collector(width, height);
    try {
        Traversal::load_document(root, collector);
    } catch (const svgpp::exception_base& e) {
        using ElementInfo = boost::error_info<svgpp::tag::error_info::xml_element, xmlNode*>;
        const xmlNode* const* el = boost::get_error_info<ElementInfo>(e);
        throw Error(path + ": " + (el ? element_name(*el) + ": " : "") + "cannot interpret it (" + e.what() + ")");
    }

    double sx = 1, sy = 1;  // without width and height the viewBox, if any, fits the image already
    if (scale) {
        if (!(std::isfinite(*scale) && *scale > 0)) {
            std::ostringstream given;
            given << *scale;
            throw Error("scale must be a positive number, got " + given.str());
        }
        sx = sy = *scale;
    } else if (attribute(root, "width") && attribute(root, "height") && collector.root_width > 0 &&
               collector.root_height > 0) {
        sx = width / collector.root_width;
        sy = height / collector.root_height;
    }
    const double tol = kSvgChordTolerance / std::max(sx, sy);

    std::vector<Polyline> out;
    std::size_t total = 0;
    for (const Shape& shape : collector.shapes()) {
        std::vector<Polyline> lines;
        try {
            lines = shape_polylines(shape.segments, shape.matrix, tol, limits.max_points);
        } catch (const Error& e) {
            throw Error(path + ": " + shape_label(shape) + ": " + e.what());
        }
        for (Polyline& line : lines) {
            for (Point& p : line) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y))
                    throw Error(path + ": " + shape_label(shape) + ": coordinates are not finite numbers");
                p = {p.x * sx - 0.5, p.y * sy - 0.5};
                if (!(std::abs(p.x) <= kMaxCoordinate && std::abs(p.y) <= kMaxCoordinate))
                    throw Error(path + ": " + shape_label(shape) + ": coordinates lie more than " +
                                max_coordinate_text() + " pixels from the image");
            }
            total += line.size();
            if (total > limits.max_points)
                throw Error(path + ": " + shape_label(shape) + ": the drawing flattens to more than its limit of " +
                            std::to_string(limits.max_points) + " points" + raise_limit("max_points"));
            out.push_back(std::move(line));
        }
    }
    if (out.empty())
        throw Error(path + ": no boundaries found: the SVG has no path, polyline, polygon, line, rect, circle or "
                           "ellipse with any length");
    return out;
}

}  // namespace

std::vector<Polyline> read_svg(const std::string& path, int width, int height, std::optional<double> scale,
                               const SvgLimits& limits) {
    return read_polylines(path, width, height, scale, limits);
}

}  // namespace bixels
