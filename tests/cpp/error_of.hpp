// The message of the bixels::Error f throws, or "no error": for tests of what a message says.
#pragma once

#include <functional>
#include <string>

#include "bixels/error.hpp"

inline std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const bixels::Error& e) {
        return e.what();
    }
    return "no error";
}
