// medialedit's native core: declarations shared by the translation units of the extension module.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>

namespace medialedit {

namespace py = pybind11;

using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;
using ByteArray = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

// Boost.Polygon's segment Voronoi diagram of segments a[i] -> b[i], read back as numpy arrays.
py::tuple voronoi(const IntArray& a, const IntArray& b);

// The corridors of a padded 0/1 mask: black and white ends of every portal, corridor after corridor.
py::tuple corridors(const ByteArray& padded);

// The shortest closed path (funnel) of every corridor.
py::tuple closed_paths(const IntArray& bflat, const IntArray& wflat, std::int64_t wp, const IntArray& table);

// Voronoi pieces (Q, 2) merged into graph edges through the vertices of degree 2.
py::tuple chains(std::int64_t n_vertices, const IntArray& pieces);

// Pairs (i < j) of closed boxes lo[i]..hi[i] that overlap or touch, sorted by (i, j).
py::tuple box_pairs(const IntArray& lo, const IntArray& hi);

}  // namespace medialedit
