// Boost.Polygon's segment Voronoi diagram, read back into numpy arrays in one pass (no Python object per
// vertex, edge or cell). The arrays are those of medialedit.core.medial.voronoi._read_back:
//   vertices (V, 2) float64; edges (H, 4) int64 rows (start, end, cell, twin), -1 for a vertex at infinity;
//   flags (H, 2) bool (is_primary, is_linear); cells (C, 3) int64 rows (source index, source category in
//   pyvoronoi's numbering, contains a point).
// Boost's construction is timed here, in C++, so that callers can compare their whole stage with it.
#include "diagram.hpp"

#include <boost/polygon/point_data.hpp>
#include <boost/polygon/segment_data.hpp>

#include <chrono>
#include <limits>
#include <stdexcept>
#include <vector>

namespace medialedit {

namespace bp = boost::polygon;
using Diagram = VoronoiDiagram;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<bp::segment_data<int>> read_segments(const IntArray& a, const IntArray& b) {
    if (a.ndim() != 2 || a.shape(1) != 2 || b.ndim() != 2 || b.shape(1) != 2 || a.shape(0) != b.shape(0)) {
        throw std::invalid_argument("voronoi: a and b must both be (n, 2) integer arrays");
    }
    const auto n = static_cast<std::size_t>(a.shape(0));
    const std::int64_t* pa = a.data();
    const std::int64_t* pb = b.data();
    constexpr std::int64_t limit = std::numeric_limits<int>::max();
    std::vector<bp::segment_data<int>> segments;
    segments.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::int64_t c[4] = {pa[2 * i], pa[2 * i + 1], pb[2 * i], pb[2 * i + 1]};
        for (std::int64_t v : c) {
            if (v > limit || v < -limit) throw std::invalid_argument("voronoi: a coordinate exceeds 32 bits");
        }
        segments.emplace_back(bp::point_data<int>(static_cast<int>(c[0]), static_cast<int>(c[1])),
                              bp::point_data<int>(static_cast<int>(c[2]), static_cast<int>(c[3])));
    }
    return segments;
}

// pyvoronoi's numbering of Boost's source categories: 0 single point, 1 segment start point, 2 segment end
// point, 3 initial segment, 4 reverse segment.
std::int64_t category(bp::SourceCategory c) {
    switch (c) {
        case bp::SOURCE_CATEGORY_SINGLE_POINT: return 0;
        case bp::SOURCE_CATEGORY_SEGMENT_START_POINT: return 1;
        case bp::SOURCE_CATEGORY_SEGMENT_END_POINT: return 2;
        case bp::SOURCE_CATEGORY_INITIAL_SEGMENT: return 3;
        case bp::SOURCE_CATEGORY_REVERSE_SEGMENT: return 4;
        default: return -1;
    }
}

}  // namespace

double construct_diagram(const IntArray& a, const IntArray& b, Diagram& vd) {
    std::vector<bp::segment_data<int>> segments = read_segments(a, b);
    py::gil_scoped_release release;
    const auto t0 = Clock::now();
    bp::construct_voronoi(segments.begin(), segments.end(), &vd);
    return seconds_since(t0);
}

py::tuple read_back(const Diagram& vd) {
    const auto V = static_cast<py::ssize_t>(vd.vertices().size());
    const auto H = static_cast<py::ssize_t>(vd.edges().size());
    const auto C = static_cast<py::ssize_t>(vd.cells().size());
    py::array_t<double> vertices({V, py::ssize_t(2)});
    IntArray edges({H, py::ssize_t(4)});
    py::array_t<bool> flags({H, py::ssize_t(2)});
    IntArray cells({C, py::ssize_t(3)});
    double* pv = vertices.mutable_data();
    std::int64_t* pe = edges.mutable_data();
    bool* pf = flags.mutable_data();
    std::int64_t* pc = cells.mutable_data();
    {
        py::gil_scoped_release release;
        const Diagram::vertex_type* v0 = vd.vertices().empty() ? nullptr : &vd.vertices().front();
        const Diagram::edge_type* e0 = vd.edges().empty() ? nullptr : &vd.edges().front();
        const Diagram::cell_type* c0 = vd.cells().empty() ? nullptr : &vd.cells().front();
        for (const auto& v : vd.vertices()) {
            *pv++ = v.x();
            *pv++ = v.y();
        }
        for (const auto& e : vd.edges()) {
            *pe++ = e.vertex0() ? static_cast<std::int64_t>(e.vertex0() - v0) : -1;
            *pe++ = e.vertex1() ? static_cast<std::int64_t>(e.vertex1() - v0) : -1;
            *pe++ = static_cast<std::int64_t>(e.cell() - c0);
            *pe++ = static_cast<std::int64_t>(e.twin() - e0);
            *pf++ = e.is_primary();
            *pf++ = e.is_linear();
        }
        for (const auto& c : vd.cells()) {
            *pc++ = static_cast<std::int64_t>(c.source_index());
            *pc++ = category(c.source_category());
            *pc++ = c.contains_point() ? 1 : 0;
        }
    }
    return py::make_tuple(vertices, edges, flags, cells);
}

py::tuple voronoi(const IntArray& a, const IntArray& b) {
    Diagram vd;
    const double construct = construct_diagram(a, b, vd);
    const auto t1 = Clock::now();
    py::tuple arrays = read_back(vd);
    py::dict timing;
    timing["construct"] = construct;
    timing["read_back"] = seconds_since(t1);
    return py::make_tuple(arrays[0], arrays[1], arrays[2], arrays[3], timing);
}

}  // namespace medialedit
