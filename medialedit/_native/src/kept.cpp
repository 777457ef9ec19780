// The kept part of the segment Voronoi diagram, classified and checked in the same call as its construction:
// the steps of medialedit/core/medial/voronoi.py (diagram_of, _inside, _check_infinite, _check_diagram) with
// the same floating-point operations in the same order, so that the kept pieces are identical bit for bit.
//
// Whatever this pass cannot settle for certain goes back to the pure steps: a both-points piece whose middle
// is too near the boundary for an exact inside test, a vertex of an infinite edge that may lie inside, a kept
// vertex that is neither near its own sites nor certainly inside, or any failed check. It then returns the raw
// diagram (as voronoi() does) and the Python checks decide, and raise, exactly as on the pure path.
#include "diagram.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace medialedit {

namespace {

using Clock = std::chrono::steady_clock;

// Bound of the rounding error of a 2x2 determinant of doubles (about 3 units in the last place of the sum of
// the absolute products; this is three times that).
constexpr double kDetError = 1e-15;

// Where points lie against the figure bounded by the segments a[i] -> b[i] (integers): an even-odd ray test
// to +x over the segments of one horizontal strip, with every orientation either certain or reported.
class Locator {
public:
    Locator(const std::int64_t* a, const std::int64_t* b, std::int64_t n) : a_(a), b_(b) {
        if (n == 0) return;
        lo_ = hi_ = static_cast<double>(a[1]);
        for (std::int64_t i = 0; i < n; ++i) {
            lo_ = std::min({lo_, double(a[2 * i + 1]), double(b[2 * i + 1])});
            hi_ = std::max({hi_, double(a[2 * i + 1]), double(b[2 * i + 1])});
        }
        k_ = std::max<std::int64_t>(1, n / 2);
        step_ = (hi_ - lo_ + 1.0) / static_cast<double>(k_);
        std::vector<std::int64_t> count(k_ + 1, 0);
        for (std::int64_t i = 0; i < n; ++i) {
            const auto [s0, s1] = strips(i);
            for (std::int64_t s = s0; s <= s1; ++s) ++count[s + 1];
        }
        for (std::int64_t s = 0; s < k_; ++s) count[s + 1] += count[s];
        start_ = count;
        items_.resize(count[k_]);
        for (std::int64_t i = 0; i < n; ++i) {
            const auto [s0, s1] = strips(i);
            for (std::int64_t s = s0; s <= s1; ++s) items_[count[s]++] = i;
        }
    }

    // 1 inside, 0 outside, -1 on the boundary or too near it to tell.
    int locate(double px, double py) const {
        if (!(py >= lo_ && py <= hi_) || !std::isfinite(px)) return 0;  // also NaN
        const std::int64_t s = strip(py);
        bool inside = false;
        for (std::int64_t k = start_[s]; k < start_[s + 1]; ++k) {
            const std::int64_t i = items_[k];
            const double ax = double(a_[2 * i]), ay = double(a_[2 * i + 1]);
            const double bx = double(b_[2 * i]), by = double(b_[2 * i + 1]);
            if (py < std::min(ay, by) || py > std::max(ay, by) || px > std::max(ax, bx)) continue;
            const bool crosses = (ay > py) != (by > py);
            if (px < std::min(ax, bx)) {
                inside ^= crosses;
                continue;
            }
            const double t1 = (bx - ax) * (py - ay), t2 = (by - ay) * (px - ax), det = t1 - t2;
            if (std::abs(det) <= kDetError * (std::abs(t1) + std::abs(t2))) return -1;
            if (crosses && ((det > 0) == (by > ay))) inside = !inside;
        }
        return inside ? 1 : 0;
    }

private:
    std::int64_t strip(double y) const {
        const double s = std::floor((y - lo_) / step_);
        return std::min<std::int64_t>(k_ - 1, std::max<std::int64_t>(0, static_cast<std::int64_t>(s)));
    }
    std::pair<std::int64_t, std::int64_t> strips(std::int64_t i) const {
        const double y0 = double(a_[2 * i + 1]), y1 = double(b_[2 * i + 1]);
        return {strip(std::min(y0, y1)), strip(std::max(y0, y1))};
    }

    const std::int64_t* a_;
    const std::int64_t* b_;
    double lo_ = 0.0, hi_ = -1.0, step_ = 1.0;
    std::int64_t k_ = 1;
    std::vector<std::int64_t> start_{0, 0}, items_;
};

// point_segment_distance of medialedit/core/shape/geometry.py, operation for operation.
double segment_distance(double px, double py, const double* s) {
    const double ax = s[0], ay = s[1], abx = s[2] - ax, aby = s[3] - ay;
    const double ll = abx * abx + aby * aby;
    double t = ll > 0 ? ((px - ax) * abx + (py - ay) * aby) / ll : 0.0;
    t = std::min(std::max(t, 0.0), 1.0);
    return std::hypot(px - (ax + t * abx), py - (ay + t * aby));
}

// The middle of a parabolic piece p -> q (focus f, directrix s0 -> s1): voronoi._interior_points.
void arc_middle(const double* p, const double* q, const double* f, const double* seg, double* mid) {
    const ParabolaFrame fr = parabola_frame(f, seg);
    const double x = 0.5 * (fr.along(p) + fr.along(q));
    const double y = (x * x + fr.h * fr.h) / (2 * fr.h);
    mid[0] = fr.ox + x * fr.dx + y * fr.nx;
    mid[1] = fr.oy + x * fr.dy + y * fr.ny;
}

struct Kept {
    std::vector<std::int64_t> start, end, left, right;
    std::vector<std::uint8_t> curved;
    std::vector<double> vertices;
    std::vector<std::int64_t> pieces;
};

struct Pass {
    const VoronoiDiagram& vd;
    const std::int64_t* a;
    const std::int64_t* b;
    const std::int64_t* nxt;
    std::int64_t n;
    double tol;
    std::vector<double> sites;  // (2n, 4): segments, then the point site at each segment's start
    Locator locator;
    Kept out;

    Pass(const VoronoiDiagram& d, const std::int64_t* a_, const std::int64_t* b_, const std::int64_t* nxt_,
         std::int64_t n_, double tol_)
        : vd(d), a(a_), b(b_), nxt(nxt_), n(n_), tol(tol_), sites(8 * n_), locator(a_, b_, n_) {
        for (std::int64_t i = 0; i < n; ++i) {
            const double s[4] = {double(a[2 * i]), double(a[2 * i + 1]), double(b[2 * i]), double(b[2 * i + 1])};
            std::copy(s, s + 4, &sites[4 * i]);
            const double p[4] = {s[0], s[1], s[0], s[1]};
            std::copy(p, p + 4, &sites[4 * (n + i)]);
        }
    }

    const double* site(std::int64_t k) const { return &sites[4 * k]; }

    std::int64_t site_of_cell(const VoronoiDiagram::cell_type& c) const {
        const auto i = static_cast<std::int64_t>(c.source_index());
        if (!c.contains_point()) return i;
        if (c.source_category() == boost::polygon::SOURCE_CATEGORY_SEGMENT_START_POINT) return n + i;
        return n + nxt[std::min(std::max<std::int64_t>(i, 0), n - 1)];
    }

    // -1: settle it on the pure path; 0 / 1: the piece is dropped / kept (voronoi._inside).
    int inside(const double* p0, const double* p1, std::int64_t l, std::int64_t r, bool curved) const {
        double mid[2] = {0.5 * (p0[0] + p1[0]), 0.5 * (p0[1] + p1[1])};
        const bool left_point = l >= n;
        if (curved) arc_middle(p0, p1, left_point ? site(l) : site(r), left_point ? site(r) : site(l), mid);
        const std::int64_t seg = left_point ? r : l;
        if (seg >= n) return locator.locate(mid[0], mid[1]);
        const double* s = site(seg);
        const double cross = (s[2] - s[0]) * (mid[1] - s[1]) - (s[3] - s[1]) * (mid[0] - s[0]);
        return cross > 0 ? 1 : 0;
    }

    // An infinite edge's finite vertex is certainly not inside and deep (voronoi._check_infinite).
    bool harmless(const double* v, std::int64_t l, std::int64_t r) const {
        const double near = 0.5e3 * tol;
        if (segment_distance(v[0], v[1], site(l)) <= near || segment_distance(v[0], v[1], site(r)) <= near) {
            return true;
        }
        return locator.locate(v[0], v[1]) == 0;
    }

    bool classify();
    bool check() const;
};

bool Pass::classify() {
    const auto& edges = vd.edges();
    if (edges.size() % 2) return false;
    const VoronoiDiagram::vertex_type* v0 = vd.vertices().empty() ? nullptr : &vd.vertices().front();
    const VoronoiDiagram::edge_type* e0 = edges.empty() ? nullptr : &edges.front();
    std::vector<double> xy(2 * vd.vertices().size());
    for (std::size_t k = 0; k < vd.vertices().size(); ++k) {
        xy[2 * k] = vd.vertices()[k].x();
        xy[2 * k + 1] = vd.vertices()[k].y();
    }
    for (std::size_t h = 0; h < edges.size(); h += 2) {
        const auto& e = edges[h];
        if (static_cast<std::size_t>(e.twin() - e0) != h + 1) return false;
        if (!e.is_primary()) continue;
        const std::int64_t s = e.vertex0() ? e.vertex0() - v0 : -1, t = e.vertex1() ? e.vertex1() - v0 : -1;
        const std::int64_t l = site_of_cell(*e.cell()), r = site_of_cell(*edges[h + 1].cell());
        if (s < 0 || t < 0) {
            const std::int64_t f = s >= 0 ? s : t;
            if (f >= 0 && !harmless(&xy[2 * f], l, r)) return false;
            continue;
        }
        const int keep = inside(&xy[2 * s], &xy[2 * t], l, r, !e.is_linear());
        if (keep < 0) return false;
        if (!keep) continue;
        out.start.push_back(s);
        out.end.push_back(t);
        out.left.push_back(l);
        out.right.push_back(r);
        out.curved.push_back(e.is_linear() ? 0 : 1);
    }
    std::vector<std::int64_t> index(vd.vertices().size(), -1);
    for (std::int64_t v : out.start) index[v] = 0;
    for (std::int64_t v : out.end) index[v] = 0;
    std::int64_t used = 0;
    for (std::size_t k = 0; k < index.size(); ++k) {
        if (index[k] < 0) continue;
        index[k] = used++;
        out.vertices.push_back(xy[2 * k]);
        out.vertices.push_back(xy[2 * k + 1]);
    }
    for (std::size_t q = 0; q < out.start.size(); ++q) {
        out.pieces.push_back(index[out.start[q]]);
        out.pieces.push_back(index[out.end[q]]);
    }
    return check();
}

// voronoi._check_diagram, certain cases only: every kept vertex finite, equidistant from the two sites of each
// piece at it, and near its own sites or certainly inside the figure.
bool Pass::check() const {
    const std::size_t V = out.vertices.size() / 2;
    if (V == 0) return false;
    for (double c : out.vertices) {
        if (!std::isfinite(c)) return false;
    }
    std::vector<double> own(V, INFINITY);
    for (std::size_t q = 0; q < out.left.size(); ++q) {
        for (int end = 0; end < 2; ++end) {
            const std::int64_t v = out.pieces[2 * q + end];
            const double* p = &out.vertices[2 * v];
            const double dl = segment_distance(p[0], p[1], site(out.left[q]));
            const double dr = segment_distance(p[0], p[1], site(out.right[q]));
            if (std::abs(dl - dr) > tol * 1e3 + 1e-9 * std::max(dl, dr)) return false;
            own[v] = std::min({own[v], dl, dr});
        }
    }
    for (std::size_t v = 0; v < V; ++v) {
        if (own[v] > 0.5e3 * tol && locator.locate(out.vertices[2 * v], out.vertices[2 * v + 1]) != 1) return false;
    }
    return true;
}

template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v, py::ssize_t cols = 0) {
    const auto n = static_cast<py::ssize_t>(v.size());
    py::array_t<T> out = cols ? py::array_t<T>({n / cols, cols}) : py::array_t<T>(n);
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

void check_points(const IntArray& a, const char* name) {
    if (a.ndim() != 2 || a.shape(1) != 2) throw std::invalid_argument(std::string(name) + " must be (n, 2)");
}

}  // namespace

py::tuple kept_diagram(const IntArray& a, const IntArray& b, const IntArray& nxt, double tol) {
    check_points(a, "kept_diagram: a");
    check_points(b, "kept_diagram: b");
    if (nxt.ndim() != 1 || nxt.shape(0) != a.shape(0)) throw std::invalid_argument("kept_diagram: next must be (n,)");
    const std::int64_t n = a.shape(0);
    for (std::int64_t i = 0; i < n; ++i) {
        if (nxt.data()[i] < 0 || nxt.data()[i] >= n) throw std::invalid_argument("kept_diagram: next is out of range");
    }
    VoronoiDiagram vd;
    py::dict timing;
    timing["construct"] = construct_diagram(a, b, vd);
    const auto t1 = Clock::now();
    bool ok = false;
    Pass pass(vd, a.data(), b.data(), nxt.data(), n, tol);
    {
        py::gil_scoped_release release;
        ok = pass.classify();
    }
    const py::tuple bare = py::make_tuple(vd.vertices().size(), vd.edges().size(), vd.cells().size());
    py::tuple result;
    if (ok) {
        py::array_t<bool> curved(static_cast<py::ssize_t>(pass.out.curved.size()));
        std::copy(pass.out.curved.begin(), pass.out.curved.end(), curved.mutable_data());
        std::vector<std::int64_t> sides(2 * pass.out.left.size());
        for (std::size_t q = 0; q < pass.out.left.size(); ++q) {
            sides[2 * q] = pass.out.left[q];
            sides[2 * q + 1] = pass.out.right[q];
        }
        result = py::make_tuple(true, to_numpy(pass.out.vertices, 2), to_numpy(pass.out.pieces, 2),
                                to_numpy(sides, 2), curved, bare, timing);
    } else {
        result = py::make_tuple(false, read_back(vd), bare, timing);
    }
    timing["classify"] = std::chrono::duration<double>(Clock::now() - t1).count();
    return result;
}

py::array_t<std::int8_t> locate(const IntArray& a, const IntArray& b, const py::array_t<double, py::array::c_style |
                                py::array::forcecast>& points) {
    check_points(a, "locate: a");
    check_points(b, "locate: b");
    if (points.ndim() != 2 || points.shape(1) != 2 || a.shape(0) != b.shape(0)) {
        throw std::invalid_argument("locate: points must be (k, 2), a and b of one length");
    }
    const Locator locator(a.data(), b.data(), a.shape(0));
    py::array_t<std::int8_t> out(points.shape(0));
    for (py::ssize_t k = 0; k < points.shape(0); ++k) {
        out.mutable_data()[k] = static_cast<std::int8_t>(locator.locate(points.data()[2 * k], points.data()[2 * k + 1]));
    }
    return out;
}

}  // namespace medialedit
