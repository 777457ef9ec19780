// The integer segment input of the Voronoi stage (medialedit/core/medial/segments.py) in one pass: the rings of
// integer-valued polygons cleaned (rings_kept with exact tests), oriented (exteriors counter-clockwise in (x, y)
// numbers, holes clockwise; a reversed ring keeps its first vertex last), the unusable ones dropped, and then
// the exact checks of the segments (no zero-length or repeated segment, no crossing, no segment end strictly
// inside another segment). Python's _from_integer_polygons + _split_and_check give the same arrays whenever
// the checks pass; when they do not (a side to split where another ring touches it, or a broken outline), the
// caller runs the Python steps, which split, describe and repair.
#include "native.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace medialedit {

namespace {

constexpr std::int64_t kMaxScaled = (std::int64_t{1} << 30) - 1;

struct P {
    std::int64_t x, y;
};

bool same(const P& a, const P& b) { return a.x == b.x && a.y == b.y; }

// rings_kept on one ring: passes that drop every repeated vertex (one equal to its successor: of a run of
// copies the last stays), else every straight one (zero cross product of the sides before and after it), while
// the ring has three or more vertices. The passes of one ring do not depend on the other rings (see the Python
// function), so ring by ring gives the same vertices.
void clean_ring(const std::vector<P>& pts, std::vector<std::int64_t>& idx) {
    std::vector<std::int64_t> keep;
    std::vector<char> drop;
    while (!idx.empty()) {
        const std::size_t m = idx.size();
        if (m < 3) return;
        drop.assign(m, 0);
        bool any = false;
        for (std::size_t k = 0; k < m; ++k) {
            if (same(pts[idx[k]], pts[idx[(k + 1) % m]])) drop[k] = 1, any = true;
        }
        if (!any) {
            for (std::size_t k = 0; k < m; ++k) {
                const P& p = pts[idx[(k + m - 1) % m]];
                const P& v = pts[idx[k]];
                const P& q = pts[idx[(k + 1) % m]];
                const __int128 ax = v.x - p.x, ay = v.y - p.y, bx = q.x - v.x, by = q.y - v.y;
                if (ax * by - ay * bx == 0) drop[k] = 1, any = true;
            }
            if (!any) return;
        }
        keep.clear();
        for (std::size_t k = 0; k < m; ++k) {
            if (!drop[k]) keep.push_back(idx[k]);
        }
        idx.swap(keep);
    }
}

// The sign of twice the signed area of a ring, exactly (coordinates relative to its first vertex, in int128).
int area_sign(const std::vector<P>& pts, const std::vector<std::int64_t>& idx) {
    if (idx.empty()) return 0;
    const P& o = pts[idx[0]];
    __int128 total = 0;
    const std::size_t m = idx.size();
    for (std::size_t k = 0; k < m; ++k) {
        const P& u = pts[idx[k]];
        const P& w = pts[idx[(k + 1) % m]];
        total += (__int128)(u.x - o.x) * (w.y - o.y) - (__int128)(w.x - o.x) * (u.y - o.y);
    }
    return (total > 0) - (total < 0);
}

std::int64_t orient(const P& a, const P& b, const P& c) {
    const __int128 v = (__int128)(b.x - a.x) * (c.y - a.y) - (__int128)(b.y - a.y) * (c.x - a.x);
    return (v > 0) - (v < 0);
}

// p (collinear with a-b when o == 0) lies strictly between a and b.
bool strictly_inside(const P& a, const P& b, const P& p, std::int64_t o) {
    if (o != 0) return false;
    const __int128 d1 = (__int128)(p.x - a.x) * (b.x - a.x) + (__int128)(p.y - a.y) * (b.y - a.y);
    const __int128 d2 = (__int128)(p.x - b.x) * (a.x - b.x) + (__int128)(p.y - b.y) * (a.y - b.y);
    return d1 > 0 && d2 > 0;
}

// Whether the segments a[i] -> b[i] pass segment_problems and need no split: no zero-length or repeated segment,
// no two crossing, no end strictly inside another (pairs of closed bounding boxes that meet, by a sweep).
bool segments_clean(const std::vector<P>& a, const std::vector<P>& b) {
    const std::size_t n = a.size();
    std::vector<P> lo(n), hi(n);
    std::vector<std::pair<std::uint64_t, std::uint64_t>> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (same(a[i], b[i])) return false;
        const bool first = a[i].x < b[i].x || (a[i].x == b[i].x && a[i].y <= b[i].y);
        const P& l = first ? a[i] : b[i];
        const P& h = first ? b[i] : a[i];
        keys[i] = {(std::uint64_t)(l.x + (1LL << 30)) << 31 | (std::uint64_t)(l.y + (1LL << 30)),
                   (std::uint64_t)(h.x + (1LL << 30)) << 31 | (std::uint64_t)(h.y + (1LL << 30))};
        lo[i] = {std::min(a[i].x, b[i].x), std::min(a[i].y, b[i].y)};
        hi[i] = {std::max(a[i].x, b[i].x), std::max(a[i].y, b[i].y)};
    }
    std::sort(keys.begin(), keys.end());
    if (std::adjacent_find(keys.begin(), keys.end()) != keys.end()) return false;
    std::vector<std::uint32_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
    std::sort(order.begin(), order.end(), [&lo](std::uint32_t u, std::uint32_t v) {
        return lo[u].x < lo[v].x || (lo[u].x == lo[v].x && u < v);
    });
    for (std::size_t p = 0; p < n; ++p) {
        const std::uint32_t i = order[p];
        for (std::size_t q = p + 1; q < n; ++q) {
            const std::uint32_t j = order[q];
            if (lo[j].x > hi[i].x) break;
            if (lo[j].y > hi[i].y || lo[i].y > hi[j].y) continue;
            const std::int64_t o1 = orient(a[i], b[i], a[j]), o2 = orient(a[i], b[i], b[j]);
            const std::int64_t o3 = orient(a[j], b[j], a[i]), o4 = orient(a[j], b[j], b[i]);
            if (o1 * o2 < 0 && o3 * o4 < 0) return false;
            if (strictly_inside(a[i], b[i], a[j], o1) || strictly_inside(a[i], b[i], b[j], o2) ||
                strictly_inside(a[j], b[j], a[i], o3) || strictly_inside(a[j], b[j], b[i], o4)) {
                return false;
            }
        }
    }
    return true;
}

}  // namespace

py::tuple integer_input(const py::array_t<double, py::array::c_style | py::array::forcecast>& coords,
                        const IntArray& sizes, const IntArray& ring_poly) {
    if (coords.ndim() != 2 || coords.shape(1) != 2 || sizes.ndim() != 1 || ring_poly.ndim() != 1 ||
        sizes.shape(0) != ring_poly.shape(0)) {
        throw std::invalid_argument("integer_input: coords (n, 2), sizes (R,) and ring_poly (R,) expected");
    }
    const std::size_t n_rings = static_cast<std::size_t>(sizes.shape(0));
    const double* c = coords.data();
    const std::int64_t* sz = sizes.data();
    const std::int64_t* rp = ring_poly.data();
    std::int64_t total = 0;
    for (std::size_t r = 0; r < n_rings; ++r) {
        if (sz[r] < 1 || (r > 0 && rp[r] < rp[r - 1])) throw std::invalid_argument("integer_input: bad rings");
        total += sz[r];
    }
    if (total != coords.shape(0)) throw std::invalid_argument("integer_input: sizes do not add up to coords");
    // status 0: the arrays are the input; 1: no usable ring; 2: the Python steps must decide (split or repair)
    std::int64_t status = 0;
    std::vector<P> pts(static_cast<std::size_t>(total));
    std::vector<std::vector<std::int64_t>> kept(n_rings);
    std::vector<int> sign(n_rings, 0);
    {
        py::gil_scoped_release release;
        for (std::int64_t i = 0; i < total; ++i) {
            const double x = c[2 * i], y = c[2 * i + 1];
            if (!(std::abs(x) <= kMaxScaled && std::abs(y) <= kMaxScaled) || x != std::nearbyint(x) ||
                y != std::nearbyint(y)) {
                status = 2;
                break;
            }
            pts[i] = {static_cast<std::int64_t>(x), static_cast<std::int64_t>(y)};
        }
        std::int64_t start = 0;
        for (std::size_t r = 0; r < n_rings && status == 0; ++r) {
            // shapely rings repeat their first point at the end
            for (std::int64_t k = start; k < start + sz[r] - 1; ++k) kept[r].push_back(k);
            clean_ring(pts, kept[r]);
            sign[r] = area_sign(pts, kept[r]);
            start += sz[r];
        }
    }
    if (status != 0) return py::make_tuple(status);
    // usable rings: three vertices or more and an area; a polygon whose exterior is not usable goes whole
    std::vector<char> usable(n_rings), exterior(n_rings), ring_ok(n_rings);
    for (std::size_t r = 0; r < n_rings; ++r) {
        usable[r] = kept[r].size() >= 3 && sign[r] != 0;
        exterior[r] = r == 0 || rp[r] != rp[r - 1];
    }
    bool poly_usable = false, any = false;
    for (std::size_t r = 0; r < n_rings; ++r) {
        if (exterior[r]) poly_usable = usable[r];
        ring_ok[r] = usable[r] && poly_usable;
        any = any || ring_ok[r];
    }
    if (!any) return py::make_tuple(std::int64_t{1});
    std::vector<P> a, b;
    std::vector<std::int64_t> nxt, ring, polygon, ring_polygon;
    std::int64_t new_ring = -1, new_poly = -1, last_poly = -1;
    for (std::size_t r = 0; r < n_rings; ++r) {
        if (!ring_ok[r]) continue;
        ++new_ring;
        if (rp[r] != last_poly) ++new_poly, last_poly = rp[r];
        ring_polygon.push_back(new_poly);
        auto& idx = kept[r];
        if ((sign[r] > 0) != static_cast<bool>(exterior[r])) std::reverse(idx.begin(), idx.end());
        const std::int64_t first = static_cast<std::int64_t>(a.size());
        const std::size_t m = idx.size();
        for (std::size_t k = 0; k < m; ++k) {
            a.push_back(pts[idx[k]]);
            nxt.push_back(first + static_cast<std::int64_t>((k + 1) % m));
            ring.push_back(new_ring);
            polygon.push_back(new_poly);
        }
    }
    b.resize(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) b[i] = a[static_cast<std::size_t>(nxt[i])];
    bool clean;
    {
        py::gil_scoped_release release;
        clean = segments_clean(a, b);
    }
    if (!clean) return py::make_tuple(std::int64_t{2});
    const auto k = static_cast<py::ssize_t>(a.size());
    IntArray verts({k, py::ssize_t{2}}), next_out(k), ring_out(k), poly_out(k);
    IntArray ring_poly_out(static_cast<py::ssize_t>(ring_polygon.size()));
    std::int64_t* pv = verts.mutable_data();
    for (py::ssize_t i = 0; i < k; ++i) pv[2 * i] = a[i].x, pv[2 * i + 1] = a[i].y;
    std::copy(nxt.begin(), nxt.end(), next_out.mutable_data());
    std::copy(ring.begin(), ring.end(), ring_out.mutable_data());
    std::copy(polygon.begin(), polygon.end(), poly_out.mutable_data());
    std::copy(ring_polygon.begin(), ring_polygon.end(), ring_poly_out.mutable_data());
    return py::make_tuple(std::int64_t{0}, verts, next_out, ring_out, poly_out, ring_poly_out);
}

}  // namespace medialedit
