// The one error channel of the C++ library: every operation that cannot do what it was
// asked throws bixels::Error (or a subclass) with a message naming the input and reason.
#pragma once

#include <stdexcept>
#include <string>

namespace bixels {

// A message as one printable line: control characters (a newline in an SVG id or a file
// name, an escape sequence) are shown as \n, \t, \xHH, so no input can forge further lines
// or drive a terminal.
inline std::string printable_message(const std::string& text) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (c == '\r') out += "\\r";
        else if (c < 0x20 || c == 0x7f) out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
        else out += ch;
    }
    return out;
}

// Bad arguments: shapes, sizes, values out of range.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(printable_message(message)) {}
};

// A file that cannot be opened, read or written; the message names the file.
class FileError : public Error {
public:
    using Error::Error;
};

}  // namespace bixels
