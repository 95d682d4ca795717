// Reading typed values off a fuzzer's byte string; past the end everything reads as zero.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace bixels::fuzz {

class Input {
public:
    Input(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
    // An integer in [lo, hi].
    int range(int lo, int hi) { return lo + int(byte() % unsigned(hi - lo + 1)); }
    template <class T>
    T raw() {
        T v{};
        std::uint8_t b[sizeof(T)] = {};
        for (auto& x : b) x = byte();
        std::memcpy(&v, b, sizeof(T));
        return v;
    }
    bool empty() const { return pos_ >= size_; }

private:
    const std::uint8_t* data_;
    std::size_t size_, pos_ = 0;
};

}  // namespace bixels::fuzz
