// medialedit's native core: Boost's segment Voronoi diagram, shared by voronoi.cpp (the raw read-back) and
// kept.cpp (the classification and checks of the kept part in the same call).
#pragma once

#include "native.hpp"

#include <boost/polygon/voronoi.hpp>

namespace medialedit {

using VoronoiDiagram = boost::polygon::voronoi_diagram<double>;

// Construct the diagram of segments a[i] -> b[i] (GIL released); returns the construction's seconds.
double construct_diagram(const IntArray& a, const IntArray& b, VoronoiDiagram& vd);

// The diagram as numpy arrays (vertices, edges, flags, cells), as medialedit.core.medial.voronoi._read_back.
py::tuple read_back(const VoronoiDiagram& vd);

}  // namespace medialedit
