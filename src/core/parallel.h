#pragma once
// Internal: row-band parallelism for the comparison passes. Every pass splits its rows into
// contiguous bands, one per thread; what a band computes does not depend on the split, and
// the bands' partial results are combined in row order, so the output is the same for every
// thread count.

#include <algorithm>
#include <thread>
#include <vector>

namespace phasespace::core {

/// The threads for a pass over `rows` rows: `requested`, or the hardware's when 0 (at most 8),
/// never more than one per 64 rows (small images stay on the calling thread).
inline int thread_count(int requested, int rows) {
    int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
    n = std::clamp(n, 1, requested > 0 ? requested : 8);
    return std::max(1, std::min(n, rows / 64));
}

/// Calls body(band, first_row, end_row) for `bands` contiguous bands of `rows` rows, band 0 on
/// the calling thread and the others on their own; returns when all are done. `body` must not
/// throw.
template <class Body>
void for_row_bands(int rows, int bands, const Body& body) {
    if (bands <= 1) {
        body(0, 0, rows);
        return;
    }
    std::vector<std::jthread> workers;
    workers.reserve(static_cast<std::size_t>(bands - 1));
    const auto first = [rows, bands](int band) {
        return static_cast<int>(static_cast<long long>(rows) * band / bands);
    };
    for (int band = 1; band < bands; ++band) {
        workers.emplace_back(
            [&body, band, b0 = first(band), b1 = first(band + 1)] { body(band, b0, b1); });
    }
    body(0, 0, first(1));
}  // the jthreads join here

}  // namespace phasespace::core
