// Splitting work over threads, in the manner of OpenImageIO's parallel_image: the caller
// gives a range and a function of a sub-range; threads == 0 means all cores. The threads
// come from one persistent pool (made once, grown on demand: a task never waits behind
// another caller's, so workers that wait on each other, as the rasteriser's wavefront
// does, always run at once). A parallel_for called from inside one runs serially
// (resolve_threads gives 1 there), so nested calls do not multiply the threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>

namespace bixels {

// threads > 0: that many; 0: all cores; inside a parallel_for: 1.
int resolve_threads(int threads);

namespace detail {
// Runs task(0) on this thread and task(1) .. task(workers - 1) on the pool, and returns
// when all have; the first exception any threw is rethrown here.
void run_on_pool(std::size_t workers, const std::function<void(std::size_t)>& task);
}  // namespace detail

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
    const std::size_t step = (n + workers - 1) / workers;
    detail::run_on_pool(workers, [&](std::size_t w) {
        const std::size_t b = begin + w * step, e = std::min(end, b + step);
        if (b < e) f(b, e);
    });
}

// Like parallel_for, but in sub-ranges `chunk` long, each taken by whichever thread is free
// next: for work whose cost varies along the range (a static split leaves one thread the
// costly end).
template <class F>
void parallel_for_dynamic(std::size_t begin, std::size_t end, int threads, std::size_t chunk, F f) {
    if (end <= begin) return;
    chunk = std::max<std::size_t>(chunk, 1);
    const std::size_t chunks = (end - begin + chunk - 1) / chunk;
    std::atomic<std::size_t> taken{0};
    parallel_for(0, std::min<std::size_t>(chunks, std::size_t(resolve_threads(threads))), threads, 1,
                 [&](std::size_t, std::size_t) {
                     for (std::size_t k; (k = taken.fetch_add(1)) < chunks;)
                         f(begin + k * chunk, std::min(end, begin + (k + 1) * chunk));
                 });
}

}  // namespace bixels
