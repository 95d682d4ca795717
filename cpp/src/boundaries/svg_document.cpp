#include "boundaries/svg_document.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "bixels/error.hpp"
#include "bixels/svg_reader.hpp"
#include "boundaries/svg_geometry.hpp"
#include "detail/input_file.hpp"

namespace bixels::svg {

namespace {

constexpr const char* kSvgNamespace = "http://www.w3.org/2000/svg";

std::string text_of(const xmlChar* s) { return s ? reinterpret_cast<const char*>(s) : ""; }
std::string local_name(const xmlNode* el) { return text_of(el->name); }

}  // namespace

std::optional<std::string> attribute(const xmlNode* el, const char* name, const char* ns) {
    xmlChar* value = ns ? xmlGetNsProp(el, reinterpret_cast<const xmlChar*>(name), reinterpret_cast<const xmlChar*>(ns))
                        : xmlGetNoNsProp(el, reinterpret_cast<const xmlChar*>(name));
    if (!value) return std::nullopt;
    std::string text = text_of(value);
    xmlFree(value);
    return text;
}

std::string element_name(const xmlNode* el) {
    std::string name = "line " + std::to_string(xmlGetLineNo(el)) + ": <" + local_name(el);
    if (const auto id = attribute(el, "id"); id && !id->empty()) name += " id='" + *id + "'";
    return name + ">";
}

namespace {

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

// Points as written in path data (SvgLimits::max_points has the rule): each command letter
// sets how many numbers make one repeat of it and how many points that is.
std::size_t path_points(const std::string& d) {
    std::size_t points = 0;
    int arity = 0, per_repeat = 0, numbers = 0;
    for (std::size_t i = 0; i < d.size();) {
        if (scan_number(d, i)) {
            if (arity > 0 && ++numbers == arity) {
                points += std::size_t(per_repeat);
                numbers = 0;
            }
            continue;
        }
        switch (d[i++]) {
            case 'M': case 'm': case 'L': case 'l': case 'T': case 't': arity = 2, per_repeat = 1; break;
            case 'H': case 'h': case 'V': case 'v': arity = 1, per_repeat = 1; break;
            case 'S': case 's': case 'Q': case 'q': arity = 4, per_repeat = 2; break;
            case 'C': case 'c': arity = 6, per_repeat = 3; break;
            case 'A': case 'a': arity = 7, per_repeat = 1; break;
            case 'Z': case 'z': arity = 0, ++points; break;
            default: continue;  // separators (anything else is refused by check_element)
        }
        numbers = 0;
    }
    return points;
}

std::size_t count_numbers(const std::string& s) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.size();)
        if (scan_number(s, i)) ++n;
        else ++i;
    return n;
}

// What a drawing holds once its <use> elements are expanded, against its limits.
struct Budget {
    const SvgLimits& limits;
    std::size_t elements = 0, shapes = 0, points = 0;
};

// Every element in document order, checked, under the depth limit and the budget (counted
// as they come, before the element is looked into, so that <use> copies cannot grow
// without bound); elements without a namespace are put into SVG's, as browsers read a
// bare <svg>.
void walk(const std::string& path, xmlNode* el, xmlNs* svg_ns, const ElementsById& ids, int depth, Budget& used) {
    for (; el; el = el->next) {
        if (el->type != XML_ELEMENT_NODE) continue;
        if (depth > kSvgMaxDepth)
            throw Error(path + ": line " + std::to_string(xmlGetLineNo(el)) + ": elements nested more than " +
                        std::to_string(kSvgMaxDepth) + " deep");
        if (!el->ns && svg_ns) el->ns = svg_ns;
        if (local_name(el) == "use") expand_use(path, el, ids);
        const auto over = [&](std::size_t limit, const std::string& what, const char* field) {
            return Error(path + ": " + element_name(el) + ": the drawing holds more than its limit of " +
                         std::to_string(limit) + " " + what + raise_limit(field));
        };
        const SvgLimits& limits = used.limits;
        used.points += path_points(attribute(el, "d").value_or("")) + count_numbers(attribute(el, "points").value_or("")) / 2;
        if (used.points > limits.max_points) throw over(limits.max_points, "points as written (in path data and points lists, <use> copies included)", "max_points");
        used.shapes += is_geometry(local_name(el));
        if (used.shapes > limits.max_shapes) throw over(limits.max_shapes, "shapes (<use> copies included)", "max_shapes");
        // Elements of any kind: a few <use> can otherwise copy empty groups without end.
        if (++used.elements > 10 * limits.max_shapes)
            throw over(10 * limits.max_shapes, "elements (ten a shape, <use> copies included)", "max_shapes");
        check_element(path, el);
        walk(path, el->children, svg_ns, ids, depth + 1, used);
    }
}

}  // namespace

XmlDocument parse_document(const std::string& path, const std::string& data, const SvgLimits& limits) {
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
    Budget used{limits};
    walk(path, root, svg_ns, ids, 1, used);
    return xml;
}

std::string read_file(const std::string& path) {
    std::uint64_t size = 0;
    if (const auto problem = detail::input_file_problem(path, &size)) throw FileError(path + ": cannot read: " + *problem);
    const auto too_large = [&](const std::string& how_large) {
        return Error(path + ": the SVG is " + how_large + "; boundaries are read from files of at most " +
                     std::to_string(kSvgMaxBytes >> 20) + " MiB");
    };
    if (size > kSvgMaxBytes) throw too_large(std::to_string(size >> 20) + " MiB");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw FileError(path + ": cannot read: " + std::strerror(errno));
    // Read in blocks up to the limit, whatever the size said: a file can grow, or (as
    // files under /proc) hold more than its size.
    std::string data;
    data.reserve(std::size_t(size));
    std::vector<char> block(1 << 16);
    while (in.read(block.data(), std::streamsize(block.size())) || in.gcount() > 0) {
        if (data.size() + std::size_t(in.gcount()) > kSvgMaxBytes)
            throw too_large("over " + std::to_string(kSvgMaxBytes >> 20) + " MiB");
        data.append(block.data(), std::size_t(in.gcount()));
    }
    if (in.bad()) throw FileError(path + ": cannot read: " + std::strerror(errno));
    return data;
}

}  // namespace bixels::svg
