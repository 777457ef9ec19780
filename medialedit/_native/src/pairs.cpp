// Candidate pairs of the exact segment checks (medialedit/core/medial/segments.py): every pair of boxes that
// overlap or touch (closed boxes), found by a sweep over the boxes sorted by their left side, instead of a
// shapely STRtree over box polygons. The pairs come back sorted by (i, j), i < j, as the pure path sorts them.
#include "native.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace medialedit {

py::tuple box_pairs(const IntArray& lo, const IntArray& hi) {
    if (lo.ndim() != 2 || lo.shape(1) != 2 || hi.ndim() != 2 || hi.shape(1) != 2 || lo.shape(0) != hi.shape(0)) {
        throw std::invalid_argument("box_pairs: lo and hi must both be (n, 2) integer arrays");
    }
    const auto n = static_cast<std::size_t>(lo.shape(0));
    const std::int64_t* pl = lo.data();
    const std::int64_t* ph = hi.data();
    std::vector<std::int64_t> first, second;
    {
        py::gil_scoped_release release;
        std::vector<std::uint32_t> order(n);
        std::iota(order.begin(), order.end(), 0U);
        std::sort(order.begin(), order.end(), [pl](std::uint32_t u, std::uint32_t v) {
            return pl[2 * u] < pl[2 * v] || (pl[2 * u] == pl[2 * v] && u < v);
        });
        std::vector<std::uint64_t> keys;
        for (std::size_t p = 0; p < n; ++p) {
            const std::uint32_t i = order[p];
            const std::int64_t x1 = ph[2 * i], y0 = pl[2 * i + 1], y1 = ph[2 * i + 1];
            for (std::size_t q = p + 1; q < n; ++q) {
                const std::uint32_t j = order[q];
                if (pl[2 * j] > x1) break;
                if (pl[2 * j + 1] <= y1 && y0 <= ph[2 * j + 1]) {
                    const std::uint64_t a = std::min(i, j), b = std::max(i, j);
                    keys.push_back((a << 32) | b);
                }
            }
        }
        std::sort(keys.begin(), keys.end());
        first.reserve(keys.size());
        second.reserve(keys.size());
        for (std::uint64_t k : keys) {
            first.push_back(static_cast<std::int64_t>(k >> 32));
            second.push_back(static_cast<std::int64_t>(k & 0xffffffffU));
        }
    }
    const auto m = static_cast<py::ssize_t>(first.size());
    IntArray i_out(m), j_out(m);
    std::copy(first.begin(), first.end(), i_out.mutable_data());
    std::copy(second.begin(), second.end(), j_out.mutable_data());
    return py::make_tuple(i_out, j_out);
}

}  // namespace medialedit
