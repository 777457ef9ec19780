// The skeleton's graph arrays from the kept diagram, natively: the steps of medialedit/core/medial/skeleton.py
// after the diagram (_split_boundary_vertices, chains, _sample_pieces with parabola.sample_arcs, _graph_arrays)
// with the same floating-point operations in the same order, so that every array is identical bit for bit.
#include "native.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace medialedit {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// point_segment_distance of medialedit/core/shape/geometry.py, operation for operation.
double distance(double px, double py, const double* s) {
    const double ax = s[0], ay = s[1], abx = s[2] - ax, aby = s[3] - ay;
    const double ll = abx * abx + aby * aby;
    double t = ll > 0 ? ((px - ax) * abx + (py - ay) * aby) / ll : 0.0;
    t = std::min(std::max(t, 0.0), 1.0);
    return std::hypot(px - (ax + t * abx), py - (ay + t * aby));
}

struct Input {
    std::vector<double> xy;           // (V, 2) scaled vertices, then the split corners
    std::vector<std::int64_t> a, b;   // piece ends (vertex numbers)
    std::vector<double> sites;        // (2n, 4) scaled sites
    std::int64_t n;
    const double* site(std::int64_t k) const { return &sites[4 * k]; }
};

// _split_boundary_vertices: every piece end at a radius-0 vertex shared with earlier ends gets its own vertex.
void split_corners(Input& in, const std::int64_t* psites) {
    const auto Q = static_cast<std::int64_t>(in.a.size());
    std::vector<std::pair<std::int64_t, std::int64_t>> zero;  // (vertex, incidence), incidence k: end k / Q
    for (std::int64_t k = 0; k < 2 * Q; ++k) {
        const std::int64_t q = k % Q, v = k < Q ? in.a[q] : in.b[q];
        if (distance(in.xy[2 * v], in.xy[2 * v + 1], in.site(psites[2 * q])) == 0) zero.emplace_back(v, k);
    }
    std::stable_sort(zero.begin(), zero.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 1; i < zero.size(); ++i) {
        if (zero[i].first != zero[i - 1].first) continue;
        const std::int64_t v = zero[i].first, k = zero[i].second, q = k % Q;
        const auto fresh = static_cast<std::int64_t>(in.xy.size() / 2);
        in.xy.push_back(in.xy[2 * v]);
        in.xy.push_back(in.xy[2 * v + 1]);
        (k < Q ? in.a[q] : in.b[q]) = fresh;
    }
}

// parabola_frame and sample_arcs of one arc p0 -> p1 (focus f, directrix seg): appends its samples to out.
void sample_arc(const double* p0, const double* p1, const double* f, const double* seg, double tol,
                std::vector<double>& out) {
    const ParabolaFrame fr = parabola_frame(f, seg);
    const double ox = fr.ox, oy = fr.oy, dx = fr.dx, dy = fr.dy, nx = fr.nx, ny = fr.ny, h = fr.h;
    const double xa = fr.along(p0), xb = fr.along(p1);
    const double m = std::max(1.0, std::ceil(std::abs(xb - xa) / std::sqrt(8.0 * h * tol)));
    const auto mi = static_cast<std::int64_t>(m);
    out.push_back(p0[0]);
    out.push_back(p0[1]);
    for (std::int64_t k = 1; k < mi; ++k) {
        const double x = xa + (xb - xa) * (static_cast<double>(k) / static_cast<double>(mi));
        const double y = (x * x + h * h) / (2.0 * h);
        out.push_back(ox + x * dx + y * nx);
        out.push_back(oy + x * dy + y * ny);
    }
    out.push_back(p1[0]);
    out.push_back(p1[1]);
}

struct Graph {
    std::vector<double> nodes, node_radius, points;
    std::vector<std::int64_t> node_degree, edge_nodes, edge_offsets, piece_edge, piece_offsets, piece_sites;
    std::vector<std::uint8_t> piece_curved;
};

// _sample_pieces: the samples of every piece in chain order, with the exact radius of each (scaled units).
void sample_pieces(const Input& in, const ChainResult& ch, const std::int64_t* psites, const bool* curved,
                   double tol, Graph& g, std::vector<double>& xy, std::vector<double>& r,
                   std::vector<std::int64_t>& first) {
    for (std::size_t i = 0; i < ch.order.size(); ++i) {
        const std::int64_t p = ch.order[i];
        const bool flip = ch.flips[i] != 0;
        const std::int64_t u = flip ? in.b[p] : in.a[p], v = flip ? in.a[p] : in.b[p];
        const std::int64_t l = psites[2 * p + (flip ? 1 : 0)], rs = psites[2 * p + (flip ? 0 : 1)];
        g.piece_sites.push_back(l);
        g.piece_sites.push_back(rs);
        g.piece_curved.push_back(curved[p] ? 1 : 0);
        first.push_back(static_cast<std::int64_t>(xy.size() / 2));
        std::int64_t radius_site = l;
        if (curved[p]) {
            const bool lp = l >= in.n;
            radius_site = lp ? l : rs;
            sample_arc(&in.xy[2 * u], &in.xy[2 * v], in.site(radius_site), in.site(lp ? rs : l), tol, xy);
        } else {
            xy.insert(xy.end(), {in.xy[2 * u], in.xy[2 * u + 1], in.xy[2 * v], in.xy[2 * v + 1]});
        }
        for (std::size_t k = r.size(); k < xy.size() / 2; ++k) {
            r.push_back(distance(xy[2 * k], xy[2 * k + 1], in.site(radius_site)));
        }
    }
}

// _graph_arrays: a non-first piece's first sample is dropped (the previous piece's end), one radius per node.
void graph_arrays(const Input& in, const ChainResult& ch, const std::vector<double>& xy,
                  const std::vector<double>& r, const std::vector<std::int64_t>& first, double sc, Graph& g) {
    const auto Q = static_cast<std::int64_t>(first.size());
    const auto E = static_cast<std::int64_t>(ch.offsets.size()) - 1;
    std::vector<std::uint8_t> keep(r.size(), 1);
    std::vector<std::uint8_t> is_first(Q, 0);
    for (std::int64_t e = 0; e < E; ++e) {
        is_first[ch.offsets[e]] = 1;
        for (std::int64_t i = ch.offsets[e]; i < ch.offsets[e + 1]; ++i) g.piece_edge.push_back(e);
    }
    for (std::int64_t i = 0; i < Q; ++i) {
        if (!is_first[i]) keep[first[i]] = 0;
    }
    std::vector<std::int64_t> new_index(r.size());
    std::int64_t kept = 0;
    for (std::size_t j = 0; j < r.size(); ++j) {
        kept += keep[j];
        new_index[j] = kept - 1;
        if (keep[j]) g.points.insert(g.points.end(), {xy[2 * j] / sc, xy[2 * j + 1] / sc, r[j] / sc});
    }
    for (std::int64_t i = 0; i < Q; ++i) g.piece_offsets.push_back(new_index[first[i]]);
    g.piece_offsets.push_back(kept);
    for (std::int64_t e = 0; e < E; ++e) g.edge_offsets.push_back(g.piece_offsets[ch.offsets[e]]);
    g.edge_offsets.push_back(kept);
    const auto N = static_cast<std::int64_t>(ch.node_vertex.size());
    g.node_radius.assign(N, 0.0);
    g.node_degree.assign(N, 0);
    g.edge_nodes = ch.edge_nodes;
    for (std::int64_t e = 0; e < E; ++e) g.node_radius[ch.edge_nodes[2 * e]] = g.points[3 * g.edge_offsets[e] + 2];
    for (std::int64_t e = 0; e < E; ++e) {
        g.node_radius[ch.edge_nodes[2 * e + 1]] = g.points[3 * (g.edge_offsets[e + 1] - 1) + 2];
    }
    for (std::int64_t e = 0; e < E; ++e) {
        g.points[3 * g.edge_offsets[e] + 2] = g.node_radius[ch.edge_nodes[2 * e]];
        g.points[3 * (g.edge_offsets[e + 1] - 1) + 2] = g.node_radius[ch.edge_nodes[2 * e + 1]];
    }
    for (std::int64_t w : ch.edge_nodes) ++g.node_degree[w];
    for (std::int64_t w : ch.node_vertex) {
        g.nodes.push_back(in.xy[2 * w] / sc);
        g.nodes.push_back(in.xy[2 * w + 1] / sc);
    }
}

template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v, py::ssize_t cols = 0) {
    const auto n = static_cast<py::ssize_t>(v.size());
    py::array_t<T> out = cols ? py::array_t<T>({n / cols, cols}) : py::array_t<T>(n);
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

Input read_input(const DoubleArray& vertices, const IntArray& pieces, const IntArray& piece_sites,
                 const py::array_t<bool>& curved, const IntArray& a, const IntArray& b) {
    const std::int64_t Q = pieces.ndim() == 2 ? pieces.shape(0) : -1;
    if (vertices.ndim() != 2 || vertices.shape(1) != 2 || Q < 0 || pieces.shape(1) != 2 ||
        piece_sites.ndim() != 2 || piece_sites.shape(0) != Q || piece_sites.shape(1) != 2 || curved.ndim() != 1 ||
        curved.shape(0) != Q || a.ndim() != 2 || a.shape(1) != 2 || b.ndim() != 2 || b.shape(1) != 2 ||
        b.shape(0) != a.shape(0)) {
        throw std::invalid_argument("skeleton_graph: the arrays do not have the shapes of a kept diagram");
    }
    Input in;
    in.n = a.shape(0);
    in.xy.assign(vertices.data(), vertices.data() + vertices.size());
    in.a.resize(Q);
    in.b.resize(Q);
    const auto V = static_cast<std::int64_t>(vertices.shape(0));
    for (std::int64_t q = 0; q < Q; ++q) {
        in.a[q] = pieces.data()[2 * q];
        in.b[q] = pieces.data()[2 * q + 1];
        const std::int64_t l = piece_sites.data()[2 * q], r = piece_sites.data()[2 * q + 1];
        if (in.a[q] < 0 || in.a[q] >= V || in.b[q] < 0 || in.b[q] >= V || l < 0 || r < 0 || l >= 2 * in.n ||
            r >= 2 * in.n) {
            throw std::invalid_argument("skeleton_graph: a piece's vertex or site is out of range");
        }
    }
    in.sites.resize(8 * in.n);
    for (std::int64_t i = 0; i < in.n; ++i) {
        const double s[4] = {double(a.data()[2 * i]), double(a.data()[2 * i + 1]), double(b.data()[2 * i]),
                             double(b.data()[2 * i + 1])};
        std::copy(s, s + 4, &in.sites[4 * i]);
        const double pt[4] = {s[0], s[1], s[0], s[1]};
        std::copy(pt, pt + 4, &in.sites[4 * (in.n + i)]);
    }
    return in;
}

}  // namespace

py::tuple skeleton_graph(const DoubleArray& vertices, const IntArray& pieces, const IntArray& piece_sites,
                         const py::array_t<bool>& curved, const IntArray& a, const IntArray& b, double scale,
                         double sample_tol) {
    Input in = read_input(vertices, pieces, piece_sites, curved, a, b);
    const std::int64_t* psites = piece_sites.data();
    const bool* pc = curved.data();
    Graph g;
    {
        py::gil_scoped_release release;
        split_corners(in, psites);
        const ChainResult ch = chain_pieces(static_cast<std::int64_t>(in.xy.size() / 2), in.a, in.b);
        std::vector<double> xy, r;
        std::vector<std::int64_t> first;
        sample_pieces(in, ch, psites, pc, sample_tol, g, xy, r, first);
        graph_arrays(in, ch, xy, r, first, scale, g);
    }
    py::array_t<bool> pcurved(static_cast<py::ssize_t>(g.piece_curved.size()));
    std::copy(g.piece_curved.begin(), g.piece_curved.end(), pcurved.mutable_data());
    return py::make_tuple(to_numpy(g.nodes, 2), to_numpy(g.node_radius), to_numpy(g.node_degree),
                          to_numpy(g.edge_nodes, 2), to_numpy(g.edge_offsets), to_numpy(g.points, 3),
                          to_numpy(g.piece_edge), to_numpy(g.piece_offsets), to_numpy(g.piece_sites, 2), pcurved);
}

}  // namespace medialedit
