// medialedit's native core: declarations shared by the translation units of the extension module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace medialedit {

namespace py = pybind11;

using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// Boost.Polygon's segment Voronoi diagram of segments a[i] -> b[i], read back as numpy arrays.
py::tuple voronoi(const IntArray& a, const IntArray& b);

// The corridors of a padded 0/1 mask: black and white ends of every portal, corridor after corridor.
py::tuple corridors(const ByteArray& padded);

// The same corridors read from the (h, w) 0/1 mask itself, in the padded frame (flat index row * (w + 2) + col of
// the mask with one background pixel all round), without making the padded copy.
py::tuple mask_corridors(const ByteArray& mask);

// The shortest closed path (funnel) of every corridor.
py::tuple closed_paths(const IntArray& bflat, const IntArray& wflat, std::int64_t wp, const IntArray& table);

// The loops of area of every closed path (cleaned, split where it touches itself), the boxes of what was cut
// off, whether the loops share no lattice point and each path gave one loop at most, and then the outer loop of
// every hole (white: one white point of each path, in image coordinates).
py::tuple corridor_loops(const IntArray& points, const IntArray& offsets, const IntArray& white);

// The certified loops as one WKB geometry: a Polygon for one outer loop, else a MultiPolygon of the outer loops in
// order, each with the holes it owns in loop order (rings closed, coordinates as float64).
py::bytes polygon_wkb(const IntArray& points, const IntArray& offsets, const IntArray& sign, const IntArray& owner);

// How many distinct values flat[starts[i]:ends[i]] hold over all ranges together.
std::int64_t distinct(const IntArray& flat, const IntArray& starts, const IntArray& ends);

// The boundary of a mask in one call: its corridors, their shortest closed paths and loops, and when the loops are
// certified, nothing of area was lost and at most max_holes corridors are holes, the figure as WKB with its
// counts (see medialedit/core/raster/boundary.py, trace_boundary).
py::tuple trace_mask(const ByteArray& mask, std::int64_t max_holes);

// The steps of trace_mask, for C++ callers: the same as mask_corridors, closed_paths, corridor_loops,
// polygon_wkb and distinct, on plain arrays (no argument checks; the GIL may be released).
void scan_mask(const std::uint8_t* m, std::int64_t h, std::int64_t w, std::vector<std::int64_t>& bs,
               std::vector<std::int64_t>& ws, std::vector<std::int64_t>& table);
void shortest_paths(const std::int64_t* pb, const std::int64_t* pw, std::int64_t n, std::int64_t wp,
                    const std::int64_t* pt, std::int64_t K, std::vector<std::int64_t>& points,
                    std::vector<std::int64_t>& offsets);
struct LoopSet {
    std::vector<std::int64_t> pts, offsets, path, sign, boxes, box_path, owner;
    bool certified = false;
};
void loops_of(const std::int64_t* pp, const std::int64_t* po, std::int64_t K, const std::int64_t* white, LoopSet& set);
py::tuple loop_set_tuple(const LoopSet& set);
std::string wkb_of(const std::int64_t* pp, const std::int64_t* po, const std::int64_t* ps, const std::int64_t* pw,
                   std::int64_t n);
std::int64_t distinct_of(const std::int64_t* pf, const std::int64_t* ps, const std::int64_t* pe, std::int64_t k);

// The chains of pieces a[q] -> b[q] (the walk of chains(), for C++ callers).
struct ChainResult {
    std::vector<std::int64_t> node_vertex, edge_nodes, order, offsets;
    std::vector<std::uint8_t> flips;
};
ChainResult chain_pieces(std::int64_t n_vertices, const std::vector<std::int64_t>& a,
                         const std::vector<std::int64_t>& b);

// The skeleton's graph arrays from the kept diagram: medialedit.core.medial.skeleton's graph steps.
py::tuple skeleton_graph(const py::array_t<double, py::array::c_style | py::array::forcecast>& vertices,
                         const IntArray& pieces, const IntArray& piece_sites, const py::array_t<bool>& curved,
                         const IntArray& a, const IntArray& b, double scale, double sample_tol);

// Voronoi pieces (Q, 2) merged into graph edges through the vertices of degree 2.
py::tuple chains(std::int64_t n_vertices, const IntArray& pieces);

// Boost's diagram of a[i] -> b[i] (b[i] = a[next[i]]) with its kept part classified and checked, or the raw
// diagram when the pure checks must decide.
py::tuple kept_diagram(const IntArray& a, const IntArray& b, const IntArray& nxt, double tol);

// The integer segment input of integer-valued polygon rings (coordinates with each ring's closing repeat, the
// ring sizes, the polygon of each ring): (0, vertices, next, ring, polygon, polygon of each ring) when the
// cleaned, oriented rings pass the exact segment checks unsplit; (1,) when no ring is usable; (2,) otherwise.
py::tuple integer_input(const py::array_t<double, py::array::c_style | py::array::forcecast>& coords,
                        const IntArray& sizes, const IntArray& ring_poly);

// Where points lie against the figure bounded by segments a[i] -> b[i]: 1 inside, 0 outside, -1 unsure.
py::array_t<std::int8_t> locate(const IntArray& a, const IntArray& b,
                                const py::array_t<double, py::array::c_style | py::array::forcecast>& points);

// Pairs (i < j) of closed boxes lo[i]..hi[i] that overlap or touch, sorted by (i, j).
py::tuple box_pairs(const IntArray& lo, const IntArray& hi);

// The local frame of a parabola with focus f and directrix seg (x0, y0, x1, y1), step for step as
// medial.voronoi.parabola_frame: the foot (ox, oy) of the focus on the directrix, the directrix's unit direction
// (dx, dy), the unit normal towards the focus (nx, ny) and the focus's distance h. A point at local abscissa x
// on the parabola has ordinate (x^2 + h^2) / (2 h).
struct ParabolaFrame {
    double ox, oy, dx, dy, nx, ny, h;
    double along(const double* p) const { return (p[0] - ox) * dx + (p[1] - oy) * dy; }
};

inline ParabolaFrame parabola_frame(const double* f, const double* seg) {
    double dx = seg[2] - seg[0], dy = seg[3] - seg[1];
    const double len = std::hypot(dx, dy);
    dx /= len;
    dy /= len;
    double nx = -dy, ny = dx;
    const double rx = f[0] - seg[0], ry = f[1] - seg[1];
    double h = rx * nx + ry * ny;
    if (h < 0) {
        nx = -nx;
        ny = -ny;
    }
    h = std::abs(h);
    const double t = rx * dx + ry * dy;
    const double ox = seg[0] + t * dx, oy = seg[1] + t * dy;
    return ParabolaFrame{ox, oy, dx, dy, nx, ny, h};
}

}  // namespace medialedit
