#pragma once
// One pool of reused worker threads for every fan-out (stepping springs, CPU line bands, image
// comparison bands, the font bake). Work is split into items whose results depend on the item
// alone, so the output is the same bytes whatever the thread count; which thread runs an item
// is left to the pool.

#include <algorithm>
#include <cstddef>
#include <functional>

namespace phasespace::core {

/// The most threads one fan-out uses, the calling thread included.
inline constexpr int kMaxThreads = 16;

/// The threads `requested` means: itself when > 0, else one per core (at least 1); at most
/// kMaxThreads either way.
int thread_count(int requested);

/// Calls body(i) for every i in [0, count) on up to `threads` threads (the calling thread
/// takes part; thread_count(threads) of them at most) and returns when all calls are done.
/// An exception from a body is rethrown here after the other calls ended (the first one).
/// May be called from inside a body: the nested call is served by the caller too, so it
/// cannot wait for itself.
void parallel_for(std::size_t count, int threads, const std::function<void(std::size_t)>& body);

/// The threads for a pass over `rows` image rows: thread_count(requested), never more than one
/// per 64 rows (small images stay on the calling thread).
inline int thread_count(int requested, int rows) {
    return std::max(1, std::min(thread_count(requested), rows / 64));
}

/// Calls body(band, first_row, end_row) for `bands` contiguous bands of `rows` rows, one band a
/// thread; returns when all are done.
template <class Body>
void for_row_bands(int rows, int bands, const Body& body) {
    if (bands <= 1) {
        body(0, 0, rows);
        return;
    }
    const auto first = [rows, bands](int band) {
        return static_cast<int>(static_cast<long long>(rows) * band / bands);
    };
    parallel_for(static_cast<std::size_t>(bands), bands, [&](std::size_t b) {
        const int band = static_cast<int>(b);
        body(band, first(band), first(band + 1));
    });
}

}  // namespace phasespace::core
