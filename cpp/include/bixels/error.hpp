// The one error channel of the C++ library: every operation that cannot do what it was
// asked throws bixels::Error (or a subclass) with a message naming the input and reason.
#pragma once

#include <stdexcept>
#include <string>

namespace bixels {

// Bad arguments: shapes, sizes, values out of range.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A file that cannot be opened, read or written; the message names the file.
class FileError : public Error {
public:
    using Error::Error;
};

}  // namespace bixels
