// The extension module medialedit._native._core: Boost's segment Voronoi diagram and the boundary's funnel.
#include "native.hpp"

#include <boost/version.hpp>

PYBIND11_MODULE(_core, m) {
    namespace py = pybind11;
    m.doc() = "medialedit's native core: Boost.Polygon's segment Voronoi diagram and the corridor funnel.";
    m.def("voronoi", &medialedit::voronoi, py::arg("a"), py::arg("b"),
          "voronoi(a, b) -> (vertices, edges, flags, cells, timing): the segment Voronoi diagram of a[i] -> b[i].");
    m.def("corridors", &medialedit::corridors, py::arg("padded"),
          "corridors(padded) -> (bs, ws, table): the portals of every corridor of a padded 0/1 mask.");
    m.def("closed_paths", &medialedit::closed_paths, py::arg("bflat"), py::arg("wflat"), py::arg("wp"),
          py::arg("table"), "closed_paths(bflat, wflat, wp, table) -> (points, offsets): each corridor's funnel.");
    m.def("chains", &medialedit::chains, py::arg("n_vertices"), py::arg("pieces"),
          "chains(n_vertices, pieces) -> (node_vertex, edge_nodes, piece_order, piece_flip, edge_piece_offsets).");
    m.def("box_pairs", &medialedit::box_pairs, py::arg("lo"), py::arg("hi"),
          "box_pairs(lo, hi) -> (i, j): the pairs i < j of closed boxes that overlap or touch, sorted.");
    m.attr("BOOST_VERSION") = BOOST_LIB_VERSION;
}
