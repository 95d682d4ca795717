#include "bixels/code_grid.hpp"

#include <string>
#include <utility>

#include "bixels/error.hpp"

namespace bixels {

namespace {

void check_size(int width, int height) {
    if (width < 0 || height < 0)
        throw Error("code grid size " + std::to_string(width) + " x " + std::to_string(height) + " is negative");
}

void check_count(std::size_t got, int width, int height) {
    check_size(width, height);
    const std::size_t want = std::size_t(width) * std::size_t(height);
    if (got != want)
        throw Error("codes hold " + std::to_string(got) + " values, expected " + std::to_string(want) + " (" +
                    std::to_string(width) + " x " + std::to_string(height) + ")");
}

}  // namespace

void CodeGrid::check_point_bits(int point_bits, const char* what) {
    if (!Code::valid_point_bits(point_bits))
        throw Error(std::string(what) + " is " + std::to_string(point_bits) + "; point bits must be " +
                    std::to_string(Code::kMinPointBits) + " to " + std::to_string(Code::kMaxPointBits) +
                    " (spec section 2a)");
}

CodeGrid::CodeGrid(int width, int height, int point_bits)
    : width_(width), height_(height), point_bits_(point_bits) {
    check_point_bits(point_bits, "point_bits");
    check_size(width, height);
    if (narrow())
        bytes_.assign(size(), std::uint8_t(Code::no_boundary(point_bits)));
    else
        words_.assign(size(), Code::no_boundary(point_bits));
}

CodeGrid::CodeGrid(int width, int height, std::vector<std::uint8_t> bytes)
    : width_(width), height_(height), bytes_(std::move(bytes)) {
    check_count(bytes_.size(), width, height);
}

CodeGrid::CodeGrid(int width, int height, int point_bits, std::vector<std::uint16_t> words)
    : width_(width), height_(height), point_bits_(point_bits) {
    check_point_bits(point_bits, "point_bits");
    check_count(words.size(), width, height);
    const std::uint32_t limit = Code::value_limit(point_bits);
    for (std::size_t k = 0; k < words.size(); ++k)
        if (words[k] >= limit)
            throw Error("code " + std::to_string(words[k]) + " at column " + std::to_string(k % std::size_t(width)) +
                        ", row " + std::to_string(k / std::size_t(width)) + " sets bits above bit " +
                        std::to_string(2 * point_bits + 1) + ": with " + std::to_string(point_bits) +
                        " point bits codes are 0-" + std::to_string(limit - 1));
    if (narrow())
        bytes_.assign(words.begin(), words.end());
    else
        words_ = std::move(words);
}

void CodeGrid::set_code(int x, int y, Code c) {
    if (c.point_bits != point_bits_ || c.bits >= Code::value_limit(point_bits_))
        throw Error("code " + std::to_string(c.bits) + " with " + std::to_string(c.point_bits) +
                    " point bits set in a grid of codes with " + std::to_string(point_bits_));
    if (narrow())
        bytes_[index(x, y)] = std::uint8_t(c.bits);
    else
        words_[index(x, y)] = c.bits;
}

}  // namespace bixels
