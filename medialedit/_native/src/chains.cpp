// Voronoi pieces merged into skeleton graph edges through the vertices of degree 2, natively: the same walk
// as medialedit/core/medial/graph.py (chains / _ChainWalker), step for step, so that both number the nodes,
// edges and pieces identically.
#include "native.hpp"

#include <stdexcept>
#include <vector>

namespace medialedit {

namespace {

struct Walker {
    const std::int64_t* a;
    const std::int64_t* b;
    std::vector<std::int64_t> start, items, node_of, node_vertex, edge_nodes, order, offsets{0};
    std::vector<std::uint8_t> is_node, used, flips;

    std::int64_t node(std::int64_t w) {
        if (node_of[w] < 0) {
            node_of[w] = static_cast<std::int64_t>(node_vertex.size());
            node_vertex.push_back(w);
        }
        return node_of[w];
    }

    void follow(std::int64_t u, std::int64_t p) {
        std::int64_t cur = u, nxt;
        while (true) {
            used[p] = 1;
            const bool flip = a[p] != cur;
            nxt = flip ? a[p] : b[p];
            order.push_back(p);
            flips.push_back(flip ? 1 : 0);
            if (is_node[nxt]) break;
            const std::int64_t i0 = start[nxt];
            p = items[i0] != p ? items[i0] : items[i0 + 1];
            cur = nxt;
        }
        const std::int64_t nu = node(u);
        edge_nodes.push_back(nu);
        edge_nodes.push_back(node(nxt));
        offsets.push_back(static_cast<std::int64_t>(order.size()));
    }
};

template <typename T>
py::array_t<T> to_numpy(const std::vector<T>& v, py::ssize_t cols = 0) {
    const auto n = static_cast<py::ssize_t>(v.size());
    py::array_t<T> out = cols ? py::array_t<T>({n / cols, cols}) : py::array_t<T>(n);
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

}  // namespace

ChainResult chain_pieces(std::int64_t n_vertices, const std::vector<std::int64_t>& a,
                         const std::vector<std::int64_t>& b) {
    const auto Q = static_cast<std::int64_t>(a.size());
    Walker w{a.data(), b.data()};
    // incidence: at each vertex the pieces starting there, then those ending there, each in piece order
    std::vector<std::int64_t> deg(n_vertices + 1, 0);
    for (std::int64_t q = 0; q < Q; ++q) {
        ++deg[a[q]];
        ++deg[b[q]];
    }
    w.start.assign(n_vertices + 1, 0);
    for (std::int64_t v = 0; v < n_vertices; ++v) w.start[v + 1] = w.start[v] + deg[v];
    w.items.resize(2 * Q);
    std::vector<std::int64_t> fill(w.start.begin(), w.start.end() - 1);
    for (std::int64_t q = 0; q < Q; ++q) w.items[fill[a[q]]++] = q;
    for (std::int64_t q = 0; q < Q; ++q) w.items[fill[b[q]]++] = q;
    w.is_node.resize(n_vertices);
    for (std::int64_t v = 0; v < n_vertices; ++v) w.is_node[v] = deg[v] != 2;
    w.used.assign(Q, 0);
    w.node_of.assign(n_vertices, -1);
    for (std::int64_t u = 0; u < n_vertices; ++u) {
        if (deg[u] == 2 || deg[u] == 0) continue;
        w.node(u);
        for (std::int64_t i = w.start[u]; i < w.start[u + 1]; ++i) {
            if (!w.used[w.items[i]]) w.follow(u, w.items[i]);
        }
    }
    for (std::int64_t q = 0; q < Q; ++q) {
        if (w.used[q]) continue;  // else a loop of degree-2 vertices only
        w.is_node[a[q]] = 1;
        w.node(a[q]);
        w.follow(a[q], q);
    }
    return {std::move(w.node_vertex), std::move(w.edge_nodes), std::move(w.order), std::move(w.offsets),
            std::move(w.flips)};
}

py::tuple chains(std::int64_t n_vertices, const IntArray& pieces) {
    if (pieces.ndim() != 2 || pieces.shape(1) != 2 || n_vertices < 0) {
        throw std::invalid_argument("chains: pieces must be a (Q, 2) integer array");
    }
    const std::int64_t Q = pieces.shape(0);
    std::vector<std::int64_t> a(Q), b(Q);
    const std::int64_t* pp = pieces.data();
    for (std::int64_t q = 0; q < Q; ++q) {
        a[q] = pp[2 * q];
        b[q] = pp[2 * q + 1];
        if (a[q] < 0 || a[q] >= n_vertices || b[q] < 0 || b[q] >= n_vertices) {
            throw std::invalid_argument("chains: a piece's vertex is out of range");
        }
    }
    ChainResult w;
    {
        py::gil_scoped_release release;
        w = chain_pieces(n_vertices, a, b);
    }
    py::array_t<bool> flip_array(static_cast<py::ssize_t>(w.flips.size()));
    std::copy(w.flips.begin(), w.flips.end(), flip_array.mutable_data());
    return py::make_tuple(to_numpy(w.node_vertex), to_numpy(w.edge_nodes, 2), to_numpy(w.order), flip_array,
                          to_numpy(w.offsets));
}

}  // namespace medialedit
