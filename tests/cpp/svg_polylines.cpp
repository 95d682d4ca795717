// Prints the polylines bixels::read_svg reads from an SVG, as JSON, for
// tests/test_plugin_boundaries.py to compare with python/bixels/svg.py's:
//   bixels_svg_polylines FILE WIDTH HEIGHT  ->  {"polylines": [[[x, y], ...], ...]}
// or {"error": "..."} with exit status 1.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "bixels/svg_reader.hpp"

namespace {

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (const char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        if (static_cast<unsigned char>(c) < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", c);
            out += escaped;
        } else {
            out += c;
        }
    }
    return out + "\"";
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: %s FILE WIDTH HEIGHT\n", argv[0]);
        return 2;
    }
    try {
        const auto lines = bixels::read_svg(argv[1], std::atoi(argv[2]), std::atoi(argv[3]));
        std::printf("{\"polylines\": [");
        for (std::size_t k = 0; k < lines.size(); ++k) {
            std::printf("%s[", k ? ", " : "");
            for (std::size_t i = 0; i < lines[k].size(); ++i)
                std::printf("%s[%.17g, %.17g]", i ? ", " : "", lines[k][i].x, lines[k][i].y);
            std::printf("]");
        }
        std::printf("]}\n");
        return 0;
    } catch (const std::exception& e) {
        std::printf("{\"error\": %s}\n", json_string(e.what()).c_str());
        return 1;
    }
}
