// Splitting work over threads, in the manner of OpenImageIO's parallel_image: the caller
// gives a range and a function of a sub-range; threads == 0 means all cores.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace bixels {

inline int resolve_threads(int threads) {
    if (threads > 0) return threads;
    const unsigned hw = std::thread::hardware_concurrency();
    return hw ? int(hw) : 1;
}

// Calls f(begin, end) on disjoint sub-ranges of [begin, end) on up to `threads` threads.
// Ranges shorter than min_chunk per thread run on fewer threads. The first exception
// thrown by any f is rethrown here once all threads have finished.
template <class F>
void parallel_for(std::size_t begin, std::size_t end, int threads, std::size_t min_chunk, F f) {
    if (end <= begin) return;
    const std::size_t n = end - begin;
    std::size_t workers = std::size_t(resolve_threads(threads));
    workers = std::max<std::size_t>(1, std::min(workers, n / std::max<std::size_t>(min_chunk, 1)));
    if (workers <= 1) {
        f(begin, end);
        return;
    }
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(workers);
    const std::size_t step = (n + workers - 1) / workers;
    for (std::size_t w = 0; w < workers; ++w) {
        const std::size_t b = begin + w * step, e = std::min(end, b + step);
        if (b >= e) break;
        pool.emplace_back([&, w, b, e] {
            try {
                f(b, e);
            } catch (...) {
                errors[w] = std::current_exception();
            }
        });
    }
    for (auto& t : pool) t.join();
    for (auto& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace bixels
