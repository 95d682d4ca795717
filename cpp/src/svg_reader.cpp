// Reading boundaries from SVG drawings (bixels/svg_reader.hpp): the one SVG reader, behind
// bixels.svg in Python and bixel:boundaries in the OpenImageIO plugin. Checks come first,
// with messages naming the element and its line; then shapes become segments, and segments
// polylines flattened within kSvgChordTolerance, all under the header's work limits.
//
// Library: SVG++ (Debian libsvgpp-dev, header-only, Boost) over libxml2. SVG++ parses what
// is tedious and easy to get subtly wrong by hand - path data, transform lists, lengths
// with units, viewBox with preserveAspectRatio, basic shapes as path commands - and hands
// us absolute path events; we keep only the flattening.
// librsvg was not an option: it renders, and gives no geometry.
#include "bixels/svg_reader.hpp"

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <type_traits>
#include <unordered_map>

// Lets SVG++ attach the offending XML element to its exceptions, for the line number.
#define SVGPP_INTERCEPT_EXCEPTIONS
#include <svgpp/policy/xml/libxml2.hpp>
#include <svgpp/svgpp.hpp>

#include "bixels/error.hpp"

namespace bixels {

namespace {

constexpr const char* kSvgNamespace = "http://www.w3.org/2000/svg";
constexpr double kPi = 3.141592653589793;

// ---- The XML document and the checks made before interpreting it -----------------------

struct XmlDocument {
    std::unique_ptr<xmlParserCtxt, void (*)(xmlParserCtxtPtr)> context{xmlNewParserCtxt(), xmlFreeParserCtxt};
    std::unique_ptr<xmlDoc, void (*)(xmlDocPtr)> doc{nullptr, xmlFreeDoc};
};

std::string text_of(const xmlChar* s) { return s ? reinterpret_cast<const char*>(s) : ""; }

// The value of an attribute, without or in the given namespace.
std::optional<std::string> attribute(const xmlNode* el, const char* name, const char* ns = nullptr) {
    xmlChar* value = ns ? xmlGetNsProp(el, reinterpret_cast<const xmlChar*>(name), reinterpret_cast<const xmlChar*>(ns))
                        : xmlGetNoNsProp(el, reinterpret_cast<const xmlChar*>(name));
    if (!value) return std::nullopt;
    std::string text = text_of(value);
    xmlFree(value);
    return text;
}

std::string local_name(const xmlNode* el) { return text_of(el->name); }

// "line 3: <path id='a'>": an element as messages name it.
std::string element_name(const xmlNode* el) {
    std::string name = "line " + std::to_string(xmlGetLineNo(el)) + ": <" + local_name(el);
    if (const auto id = attribute(el, "id"); id && !id->empty()) name += " id='" + *id + "'";
    return name + ">";
}

// A quoted excerpt of an attribute's value for messages, as Python's repr of [:80].
std::string excerpt(const std::string& value) { return "'" + value.substr(0, 80) + "'"; }

bool is_space_or_comma(char c) { return c == ',' || std::isspace(static_cast<unsigned char>(c)); }

// Matches a number at s[i], advancing i past it: [-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?
bool scan_number(const std::string& s, std::size_t& i) {
    std::size_t j = i;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t digits = j;
    while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
    bool any = j > digits;
    if (j < s.size() && s[j] == '.') {
        const std::size_t fraction = ++j;
        while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
        any = any || j > fraction;
    }
    if (!any) return false;
    if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
        std::size_t k = j + 1;
        if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
        const std::size_t exponent = k;
        while (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) ++k;
        if (k > exponent) j = k;
    }
    i = j;
    return true;
}

bool is_number(const std::string& s) {
    std::size_t i = 0;
    return scan_number(s, i) && i == s.size();
}

// Tokens separated by spaces and commas (Python's re.split(r"[\s,]+", s.strip()) without empties).
std::vector<std::string> split_list(const std::string& s) {
    std::vector<std::string> tokens;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && is_space_or_comma(s[i])) ++i;
        const std::size_t start = i;
        while (i < s.size() && !is_space_or_comma(s[i])) ++i;
        if (i > start) tokens.push_back(s.substr(start, i - start));
    }
    return tokens;
}

// A transform list: matrix/translate/scale/rotate/skewX/skewY(numbers).
bool is_transform_list(const std::string& s) {
    static const char* const kNames[] = {"matrix", "translate", "scale", "rotate", "skewX", "skewY"};
    std::size_t i = 0;
    const auto skip = [&](bool commas) {
        while (i < s.size() && (commas ? is_space_or_comma(s[i]) : std::isspace(static_cast<unsigned char>(s[i]))))
            ++i;
    };
    skip(true);
    while (i < s.size()) {
        const char* const* name = std::find_if(std::begin(kNames), std::end(kNames), [&](const char* n) {
            return s.compare(i, std::strlen(n), n) == 0;
        });
        if (name == std::end(kNames)) return false;
        i += std::strlen(*name);
        skip(false);
        if (i >= s.size() || s[i] != '(') return false;
        ++i;
        skip(false);
        if (scan_number(s, i))
            for (;;) {
                const std::size_t before = i;
                skip(true);
                if (i == before || !scan_number(s, i)) {
                    i = before;
                    break;
                }
            }
        skip(false);
        if (i >= s.size() || s[i] != ')') return false;
        ++i;
        skip(true);
    }
    return true;
}

// A length: a number with an optional unit.
bool is_length(const std::string& s) {
    static const char* const kUnits[] = {"px", "pt", "pc", "mm", "cm", "in", "em", "ex", "%"};
    std::size_t i = 0;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (!scan_number(s, i)) return false;
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    for (const char* unit : kUnits)
        if (s.compare(i, std::strlen(unit), unit) == 0) {
            i += std::strlen(unit);
            break;
        }
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    return i == s.size();
}

bool is_geometry(const std::string& tag) {
    return tag == "path" || tag == "polyline" || tag == "polygon" || tag == "line" || tag == "rect" ||
           tag == "circle" || tag == "ellipse";
}

bool is_path_command(char c) { return std::strchr("MmZzLlHhVvCcSsQqTtAa", c) != nullptr && c != '\0'; }

// The first number in s too large for a double (such as 1e999), if any: SVG++ would refuse
// the whole attribute as invalid without saying why.
std::optional<std::string> overflowing_number(const std::string& s) {
    for (std::size_t i = 0; i < s.size();) {
        const std::size_t start = i;
        if (!scan_number(s, i)) {
            ++i;
            continue;
        }
        const std::string number = s.substr(start, i - start);
        if (!std::isfinite(std::strtod(number.c_str(), nullptr))) return number;
    }
    return std::nullopt;
}

// Refuses, naming the element, what would otherwise be silently dropped or misread.
void check_element(const std::string& path, const xmlNode* el) {
    const auto fail = [&](const std::string& reason) { throw Error(path + ": " + element_name(el) + ": " + reason); };
    const std::string tag = local_name(el);
    if (tag == "text")
        fail("text is not a boundary; convert it to paths first (for example Inkscape's Object to Path)");
    if (const auto t = attribute(el, "transform"); t && !is_transform_list(*t))
        fail("cannot interpret transform " + excerpt(*t));
    if (const auto v = attribute(el, "viewBox")) {
        const std::vector<std::string> box = split_list(*v);
        if (box.size() != 4 || !std::all_of(box.begin(), box.end(), is_number) ||
            std::strtod(box[2].c_str(), nullptr) < 0 || std::strtod(box[3].c_str(), nullptr) < 0)
            fail("viewBox " + excerpt(*v) + " is not four numbers (x, y, width, height)");
    }
    if (!is_geometry(tag)) return;
    for (const char* n : {"d", "points", "x", "y", "width", "height", "x1", "y1", "x2", "y2", "cx", "cy", "r", "rx", "ry"})
        if (const auto value = attribute(el, n))
            if (const auto number = overflowing_number(*value))
                fail(std::string("attribute ") + n + " holds a number that is not finite (" + number->substr(0, 40) + ")");
    if (tag == "path") {
        const std::string d = attribute(el, "d").value_or("");
        const bool foreign = std::any_of(d.begin(), d.end(), [](char c) {
            return !(is_path_command(c) || std::isdigit(static_cast<unsigned char>(c)) ||
                     std::strchr("eE.,+-", c) || std::isspace(static_cast<unsigned char>(c)));
        });
        if (foreign) fail("cannot parse path data " + excerpt(d));
    } else if (tag == "polyline" || tag == "polygon") {
        const std::string points = attribute(el, "points").value_or("");
        const std::vector<std::string> tokens = split_list(points);
        if (!std::all_of(tokens.begin(), tokens.end(), is_number))
            fail("points " + excerpt(points) + " are not all numbers");
        if (tokens.size() % 2) fail("points hold an odd number of coordinates (" + std::to_string(tokens.size()) + ")");
    } else {
        std::vector<const char*> names;
        if (tag == "line") names = {"x1", "y1", "x2", "y2"};
        else if (tag == "rect") names = {"x", "y", "width", "height", "rx", "ry"};
        else if (tag == "circle") names = {"cx", "cy", "r"};
        else names = {"cx", "cy", "rx", "ry"};
        for (const char* n : names) {
            const auto value = attribute(el, n);
            if (!value) continue;
            const std::string& v = *value;
            const bool radius = std::strcmp(n, "rx") == 0 || std::strcmp(n, "ry") == 0;
            const std::vector<std::string> stripped = split_list(v);
            if (radius && stripped.size() == 1 && stripped[0] == "auto") continue;
            if (!is_length(v)) fail(std::string("attribute ") + n + "=" + excerpt(v) + " is not a length");
            const bool size = radius || !std::strcmp(n, "width") || !std::strcmp(n, "height") || !std::strcmp(n, "r");
            if (size && v.find_first_not_of(" \t\r\n") != std::string::npos && v[v.find_first_not_of(" \t\r\n")] == '-')
                fail(std::string("attribute ") + n + "=" + excerpt(v) + " is negative");
        }
    }
}

using ElementsById = std::unordered_map<std::string, const xmlNode*>;

void index_ids(const xmlNode* el, ElementsById& ids) {
    for (; el; el = el->next) {
        if (el->type != XML_ELEMENT_NODE) continue;
        if (const auto id = attribute(el, "id")) ids.emplace(*id, el);
        index_ids(el->children, ids);
    }
}

// <use href="#id" x y> (SVG++ would need a traversal of its own for it): a group with the
// use's transform, then translate(x, y), holding a copy of the element. A <symbol> or <svg> would need its own viewport: refused rather than dropped.
void expand_use(const std::string& path, xmlNode* use, const ElementsById& ids) {
    const std::string ref =
        attribute(use, "href").value_or(attribute(use, "href", "http://www.w3.org/1999/xlink").value_or(""));
    const auto target = ref.size() > 1 && ref[0] == '#' ? ids.find(ref.substr(1)) : ids.end();
    if (target == ids.end()) return;  // names nothing: draws nothing
    if (const std::string tag = local_name(target->second); tag == "symbol" || tag == "svg")
        throw Error(path + ": " + element_name(use) + ": a <use> of an <" + tag + "> is not read here; "
                    "use a <g> instead");
    const std::string transform = attribute(use, "transform").value_or("") + " translate(" +
                                  attribute(use, "x").value_or("0") + " " + attribute(use, "y").value_or("0") + ")";
    xmlNodeSetName(use, reinterpret_cast<const xmlChar*>("g"));
    xmlSetProp(use, reinterpret_cast<const xmlChar*>("transform"), reinterpret_cast<const xmlChar*>(transform.c_str()));
    for (const char* gone : {"x", "y", "width", "height"}) xmlUnsetProp(use, reinterpret_cast<const xmlChar*>(gone));
    for (xmlAttr* a = use->properties; a;) {  // href, with or without the xlink namespace
        xmlAttr* next = a->next;
        if (text_of(a->name) == "href") xmlRemoveProp(a);
        a = next;
    }
    xmlAddChild(use, xmlDocCopyNode(const_cast<xmlNode*>(target->second), use->doc, 1));
}

// What a drawing may hold once its <use> elements are expanded.
struct Budget {
    std::size_t elements = 0, shapes = 0, commands = 0;
};
// Elements of any kind, <use> copies included: a few <use> can otherwise copy without end.
constexpr std::size_t kMaxElements = 10 * kSvgMaxShapes;

// Every element in document order, checked, under the depth and size limits (counted as they
// come, so that <use> copies cannot grow without bound); elements without a namespace are
// put into SVG's, as browsers read a bare <svg>.
void walk(const std::string& path, xmlNode* el, xmlNs* svg_ns, const ElementsById& ids, int depth, Budget& used) {
    for (; el; el = el->next) {
        if (el->type != XML_ELEMENT_NODE) continue;
        if (depth > kSvgMaxDepth)
            throw Error(path + ": line " + std::to_string(xmlGetLineNo(el)) + ": elements nested more than " +
                        std::to_string(kSvgMaxDepth) + " deep");
        if (!el->ns && svg_ns) el->ns = svg_ns;
        if (local_name(el) == "use") expand_use(path, el, ids);
        const std::string d = attribute(el, "d").value_or(""), points = attribute(el, "points").value_or("");
        used.commands += std::size_t(std::count_if(d.begin(), d.end(), is_path_command)) +
                         std::size_t(std::count(points.begin(), points.end(), ','));
        used.shapes += is_geometry(local_name(el));
        if (++used.elements > kMaxElements || used.commands > kSvgMaxCommands || used.shapes > kSvgMaxShapes)
            throw Error(path + ": the drawing is too large to read here (over " + std::to_string(kSvgMaxShapes) +
                        " shapes, " + std::to_string(kSvgMaxCommands) + " path commands or " +
                        std::to_string(kMaxElements) + " elements): simplify or split it");
        check_element(path, el);
        walk(path, el->children, svg_ns, ids, depth + 1, used);
    }
}

XmlDocument parse_document(const std::string& path, const std::string& data) {
    static std::once_flag initialised;  // before threads race to do it lazily
    std::call_once(initialised, xmlInitParser);
    XmlDocument xml;
    if (!xml.context) throw Error(path + ": cannot allocate an XML parser");
    // No network, no entity expansion into the tree, no DTD loading: a drawing is data.
    xml.doc.reset(xmlCtxtReadMemory(xml.context.get(), data.data(), int(data.size()), path.c_str(), nullptr,
                                    XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING));
    if (!xml.doc) {
        const xmlError* e = xmlCtxtGetLastError(xml.context.get());
        // libxml2 stops at 256 levels (xmlParserMaxDepth), past our own limit: say so as walk() would.
        if (e && e->code == XML_ERR_INTERNAL_ERROR && e->message && std::strstr(e->message, "Excessive depth"))
            throw Error(path + ": line " + std::to_string(e->line) + ": elements nested more than " +
                        std::to_string(kSvgMaxDepth) + " deep");
        std::string message = e && e->message ? e->message : "unreadable XML";
        while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) message.pop_back();
        throw Error(path + ": malformed SVG: " + message + (e ? ": line " + std::to_string(e->line) : ""));
    }
    // Entities could expand without bound or read other files: refused, whatever they hold.
    if (const xmlDtd* dtd = xml.doc->intSubset; dtd && dtd->entities)
        throw Error(path + ": malformed SVG: the document declares entities (entity declarations are not read)");
    xmlNode* root = xmlDocGetRootElement(xml.doc.get());
    if (!root || local_name(root) != "svg")
        throw Error(path + ": not an SVG document (its root element is not <svg>)");
    xmlNs* svg_ns = nullptr;
    if (!root->ns) {
        svg_ns = xmlNewNs(root, reinterpret_cast<const xmlChar*>(kSvgNamespace), nullptr);
    } else if (text_of(root->ns->href) != kSvgNamespace) {
        throw Error(path + ": not an SVG drawing: the root element, " + element_name(root) +
                    ", is not an SVG <svg> (check its xmlns)");
    }
    ElementsById ids;
    index_ids(root, ids);
    Budget used;
    walk(path, root, svg_ns, ids, 1, used);
    return xml;
}

// ---- Geometry: segments of a shape, and their flattening --------------------------------

struct Matrix {
    double a = 1, b = 0, c = 0, d = 1, e = 0, f = 0;  // x' = a x + c y + e, y' = b x + d y + f

    Point operator()(Point p) const { return {p.x * a + p.y * c + e, p.x * b + p.y * d + f}; }
    Point linear(Point v) const { return {v.x * a + v.y * c, v.x * b + v.y * d}; }
    Matrix then_local(const Matrix& m) const {  // this * m: m applies first
        return {a * m.a + c * m.b, b * m.a + d * m.b, a * m.c + c * m.d,
                b * m.c + d * m.d, a * m.e + c * m.f + e, b * m.e + d * m.f + f};
    }
};

// An elliptical arc in centre form, in the shape's own coordinates.
struct Arc {
    Point center;
    double rx = 0, ry = 0, rotation = 0, start_angle = 0, sweep = 0;

    Point at(double t) const {
        const double cr = std::cos(rotation), sr = std::sin(rotation), ct = std::cos(t), st = std::sin(t);
        return {center.x + rx * ct * cr - ry * st * sr, center.y + rx * ct * sr + ry * st * cr};
    }
};

struct Segment {
    enum Kind { Move, Line, Quadratic, Cubic, EllipticalArc, Close } kind;
    std::array<Point, 4> points{};  // start, then the controls and the end (Move, Line: [0] is the end)
    Arc arc{};                      // EllipticalArc: points[0] start, points[1] end
};

double length(Point v) { return std::hypot(v.x, v.y); }
Point operator-(Point p, Point q) { return {p.x - q.x, p.y - q.y}; }
Point operator+(Point p, Point q) { return {p.x + q.x, p.y + q.y}; }
Point operator*(double s, Point p) { return {s * p.x, s * p.y}; }
double dot(Point p, Point q) { return p.x * q.x + p.y * q.y; }

// The curve lies in its control points' hull, so once those lie within tol of the chord,
// so does the curve.
void halve(const Point* control, int n, double tol, Polyline& out, int depth) {
    const Point p0 = control[0], pn = control[n - 1], chord = pn - p0;
    const double length2 = dot(chord, chord);
    double worst = 0;
    for (int k = 1; k < n - 1; ++k) {
        const double t = length2 == 0 ? 0.0 : std::min(1.0, std::max(0.0, dot(control[k] - p0, chord) / length2));
        worst = std::max(worst, length(control[k] - (p0 + t * chord)));
    }
    if (worst <= tol || depth >= 40) {
        out.push_back(pn);
        return;
    }
    // de Casteljau at t = 1/2
    std::array<Point, 4> left{}, right{}, level{};
    std::copy(control, control + n, level.begin());
    left[0] = control[0];
    right[0] = control[n - 1];
    for (int m = n; m > 1; --m) {
        for (int k = 0; k < m - 1; ++k) level[k] = 0.5 * (level[k] + level[k + 1]);
        left[n - m + 1] = level[0];
        right[n - m + 1] = level[m - 2];
    }
    std::reverse(right.begin(), right.begin() + n);
    halve(left.data(), n, tol, out, depth + 1);
    halve(right.data(), n, tol, out, depth + 1);
}

void flatten_bezier(const Point* control, int n, double tol, Polyline& out) {
    for (int k = 0; k < n; ++k)
        if (!std::isfinite(control[k].x) || !std::isfinite(control[k].y))
            throw Error("curve control points are not finite numbers");
    // Uniform steps of 1/m would do with m^2 >= max|B''| / (8 tol); halving needs no more.
    const int degree = n - 1;
    double bend = 0;
    for (int k = 0; k + 2 < n; ++k)
        bend = std::max(bend, length(control[k] - 2.0 * control[k + 1] + control[k + 2]));
    if (std::sqrt(degree * (degree - 1) * bend / (8 * tol)) > double(kSvgMaxPoints))
        throw Error("a curve needs more than " + std::to_string(kSvgMaxPoints) + " points to flatten");
    halve(control, n, tol, out, 0);
}

// The arc in the image is a unit circle's arc through the linear map A = [u v] (its axis
// vectors through m), and the curve's distance from a chord is A applied to the circle's,
// at most A's largest singular value r times it: the step bound of a circle of radius r
// holds. (r is the transformed ellipse's larger semi-axis; under a skew it exceeds |u| and |v|.)
void flatten_arc(const Arc& arc, const Matrix& m, Point end, double tol, Polyline& out) {
    const Point axis_x{std::cos(arc.rotation), std::sin(arc.rotation)}, axis_y{-axis_x.y, axis_x.x};
    Point u = m.linear(arc.rx * axis_x), v = m.linear(arc.ry * axis_y);
    const double scale = std::max(length(u), length(v));  // to square without overflow
    if (scale > 0 && std::isfinite(scale)) {
        u = (1 / scale) * u;
        v = (1 / scale) * v;
    }
    const double uu = dot(u, u), vv = dot(v, v), uv = dot(u, v);
    const double r = scale * std::sqrt((uu + vv + std::hypot(uu - vv, 2 * uv)) / 2);
    if (!std::isfinite(r) || !std::isfinite(arc.sweep))
        throw Error("an arc's radii or angles are not finite numbers");
    if (r <= tol || arc.sweep == 0) {
        out.push_back(end);
        return;
    }
    const double step = 2 * std::acos(std::max(-1.0, 1 - tol / r));
    const double steps = std::max(1.0, std::ceil(std::abs(arc.sweep) / step));
    if (steps > double(kSvgMaxPoints)) {
        std::ostringstream radius;
        radius << r;
        throw Error("an arc of radius " + radius.str() + " needs more than " + std::to_string(kSvgMaxPoints) +
                    " points");
    }
    const long n = long(steps);
    for (long k = 1; k < n; ++k) out.push_back(m(arc.at(arc.start_angle + arc.sweep * (double(k) / double(n)))));
    out.push_back(end);  // exactly the end point, not a rounded one
}

// SVG's endpoint arc parameters to centre form (SVG 1.1 F.6.5, radii scaled up as F.6.6).
// Null for an arc that is a straight line (a zero radius).
std::optional<Arc> center_arc(Point p1, Point p2, double rx, double ry, double rotation_degrees, bool large,
                              bool sweep) {
    rx = std::abs(rx);
    ry = std::abs(ry);
    if (rx == 0 || ry == 0) return std::nullopt;
    Arc arc;
    arc.rotation = rotation_degrees * kPi / 180;
    const double cr = std::cos(arc.rotation), sr = std::sin(arc.rotation);
    const double dx = (p1.x - p2.x) / 2, dy = (p1.y - p2.y) / 2;
    const double x1 = cr * dx + sr * dy, y1 = -sr * dx + cr * dy;
    const double lambda = x1 * x1 / (rx * rx) + y1 * y1 / (ry * ry);
    if (lambda > 1) {
        rx *= std::sqrt(lambda);
        ry *= std::sqrt(lambda);
    }
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    const double coef = (large != sweep ? 1 : -1) * (den == 0 ? 0.0 : std::sqrt(std::max(0.0, num / den)));
    const double cx1 = coef * rx * y1 / ry, cy1 = -coef * ry * x1 / rx;
    arc.center = {cr * cx1 - sr * cy1 + (p1.x + p2.x) / 2, sr * cx1 + cr * cy1 + (p1.y + p2.y) / 2};
    arc.rx = rx;
    arc.ry = ry;
    arc.start_angle = std::atan2((y1 - cy1) / ry, (x1 - cx1) / rx);
    double delta = std::atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx) - arc.start_angle;
    if (sweep && delta < 0) delta += 2 * kPi;
    if (!sweep && delta > 0) delta -= 2 * kPi;
    arc.sweep = p1 == p2 ? 0.0 : delta;
    return arc;
}

// A shape's polylines from its segments, transformed by m.
std::vector<Polyline> shape_polylines(const std::vector<Segment>& segments, const Matrix& m, double tol) {
    std::vector<Polyline> lines;
    Polyline current;
    std::optional<Point> start;
    std::size_t finished = 0;
    const auto finish = [&] {
        if (current.size() > 1) {
            finished += current.size();
            lines.push_back(std::move(current));
        }
        current.clear();
    };
    for (const Segment& seg : segments) {
        if (finished + current.size() > kSvgMaxPoints)
            throw Error("the shape flattens to more than " + std::to_string(kSvgMaxPoints) + " points");
        if (seg.kind == Segment::Move) {
            finish();
            current = {m(seg.points[0])};
            start = current[0];
            continue;
        }
        if (current.empty()) current = {start ? *start : m(seg.points[0])};  // resumes after a close
        switch (seg.kind) {
        case Segment::Close:
            if (start && current.back() != *start) current.push_back(*start);
            finish();
            break;
        case Segment::Line: current.push_back(m(seg.points[0])); break;
        case Segment::Quadratic:
        case Segment::Cubic: {
            const int n = seg.kind == Segment::Quadratic ? 3 : 4;
            std::array<Point, 4> control{};
            for (int k = 0; k < n; ++k) control[k] = m(seg.points[k]);
            flatten_bezier(control.data(), n, tol, current);
            break;
        }
        case Segment::EllipticalArc: flatten_arc(seg.arc, m, m(seg.points[1]), tol, current); break;
        case Segment::Move: break;
        }
    }
    finish();
    return lines;
}

// ---- SVG++: the document's shapes as segments, with their transforms ---------------------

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

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path + ": cannot read: " + std::strerror(errno));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size > std::streamoff(kSvgMaxBytes))
        throw Error(path + ": the SVG is " + std::to_string(size >> 20) + " MiB; boundaries are read from files of at most " +
                    std::to_string(kSvgMaxBytes >> 20) + " MiB");
    in.seekg(0);
    std::ostringstream data;
    data << in.rdbuf();
    if (in.bad()) throw FileError(path + ": cannot read: " + std::strerror(errno));
    return data.str();
}

std::string shape_label(const Shape& shape) {
    return "<" + shape.tag + (shape.id.empty() ? "" : " id='" + shape.id + "'") + ">";
}

std::vector<Polyline> read_polylines(const std::string& path, int width, int height, std::optional<double> scale) {
    if (width < 1 || height < 1) throw Error("read_svg needs a positive image size");
    const XmlDocument xml = parse_document(path, read_file(path));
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
            lines = shape_polylines(shape.segments, shape.matrix, tol);
        } catch (const Error& e) {
            throw Error(path + ": " + shape_label(shape) + ": " + e.what());
        }
        for (Polyline& line : lines) {
            for (Point& p : line) {
                if (!std::isfinite(p.x) || !std::isfinite(p.y))
                    throw Error(path + ": " + shape_label(shape) + ": coordinates are not finite numbers");
                p = {p.x * sx - 0.5, p.y * sy - 0.5};
                if (!(std::abs(p.x) <= 1e12 && std::abs(p.y) <= 1e12))
                    throw Error(path + ": " + shape_label(shape) + ": coordinates lie more than 1e12 pixels from the image");
            }
            total += line.size();
            if (total > kSvgMaxPoints)
                throw Error(path + ": the drawing flattens to more than " + std::to_string(kSvgMaxPoints) + " points");
            out.push_back(std::move(line));
        }
    }
    if (out.empty())
        throw Error(path + ": no boundaries found: the SVG has no path, polyline, polygon, line, rect, circle or "
                           "ellipse with any length");
    return out;
}

}  // namespace

std::vector<Polyline> read_svg(const std::string& path, int width, int height, std::optional<double> scale) {
    return read_polylines(path, width, height, scale);
}

}  // namespace bixels
