// The extension module medialedit._native._core: Boost's segment Voronoi diagram and the boundary's funnel.
#include "native.hpp"

#include <boost/version.hpp>

PYBIND11_MODULE(_core, m) {
    namespace py = pybind11;
    m.doc() = "medialedit's native core: Boost.Polygon's segment Voronoi diagram and the corridor funnel.";
    m.def("voronoi", &medialedit::voronoi, py::arg("a"), py::arg("b"),
          "voronoi(a, b) -> (vertices, edges, flags, cells, timing): the segment Voronoi diagram of a[i] -> b[i].");
    m.def("kept_diagram", &medialedit::kept_diagram, py::arg("a"), py::arg("b"), py::arg("next"), py::arg("tol"),
          "kept_diagram(a, b, next, tol) -> (True, vertices, pieces, piece_sites, curved, bare, timing) or "
          "(False, (vertices, edges, flags, cells), bare, timing): the kept, checked part of the diagram.");
    m.def("locate", &medialedit::locate, py::arg("a"), py::arg("b"), py::arg("points"),
          "locate(a, b, points) -> int8 (k,): 1 inside the figure bounded by a[i] -> b[i], 0 outside, -1 unsure.");
    m.def("corridors", &medialedit::corridors, py::arg("padded"),
          "corridors(padded) -> (bs, ws, table): the portals of every corridor of a padded 0/1 mask.");
    m.def("mask_corridors", &medialedit::mask_corridors, py::arg("mask"),
          "mask_corridors(mask) -> (bs, ws, table): corridors(padded) of the mask padded with one background pixel "
          "all round, read from the mask itself.");
    m.def("closed_paths", &medialedit::closed_paths, py::arg("bflat"), py::arg("wflat"), py::arg("wp"),
          py::arg("table"), "closed_paths(bflat, wflat, wp, table) -> (points, offsets): each corridor's funnel.");
    m.def("corridor_loops", &medialedit::corridor_loops, py::arg("points"), py::arg("offsets"), py::arg("white"),
          "corridor_loops(points, offsets, white) -> (loop points, loop offsets, loop path, loop sign, boxes, box "
          "path, certified, hole owners): the loops of area of every closed path, the boxes of what each lost, and "
          "when the loops share no lattice point, the outer loop of every hole.");
    m.def("polygon_wkb", &medialedit::polygon_wkb, py::arg("points"), py::arg("offsets"), py::arg("sign"),
          py::arg("owner"),
          "polygon_wkb(points, offsets, sign, owner) -> bytes: the certified loops as one WKB Polygon or "
          "MultiPolygon, each outer loop in order with the holes it owns.");
    m.def("trace_mask", &medialedit::trace_mask, py::arg("mask"), py::arg("max_holes"),
          "trace_mask(mask, max_holes) -> (bs, ws, table, loops or None, (wkb, dropped, filled, outers, holes) or "
          "None): mask_corridors, then when at most max_holes corridors are holes closed_paths and corridor_loops, "
          "and the figure when the loops alone make it.");
    m.def("distinct", &medialedit::distinct, py::arg("flat"), py::arg("starts"), py::arg("ends"),
          "distinct(flat, starts, ends) -> int: how many distinct values the ranges flat[starts[i]:ends[i]] hold.");
    m.def("skeleton_graph", &medialedit::skeleton_graph, py::arg("vertices"), py::arg("pieces"),
          py::arg("piece_sites"), py::arg("curved"), py::arg("a"), py::arg("b"), py::arg("scale"),
          py::arg("sample_tol"),
          "skeleton_graph(...) -> (nodes, node_radius, node_degree, edge_nodes, edge_offsets, points, piece_edge, "
          "piece_offsets, piece_sites, piece_curved): the skeleton's arrays from the kept diagram.");
    m.def("chains", &medialedit::chains, py::arg("n_vertices"), py::arg("pieces"),
          "chains(n_vertices, pieces) -> (node_vertex, edge_nodes, piece_order, piece_flip, edge_piece_offsets).");
    m.def("box_pairs", &medialedit::box_pairs, py::arg("lo"), py::arg("hi"),
          "box_pairs(lo, hi) -> (i, j): the pairs i < j of closed boxes that overlap or touch, sorted.");
    m.def("integer_input", &medialedit::integer_input, py::arg("coords"), py::arg("sizes"), py::arg("ring_poly"),
          "integer_input(coords, sizes, ring_poly) -> (0, vertices, next, ring, polygon, ring_polygon), or (1,) "
          "when no ring is usable, or (2,) when the segments need the Python steps (a split or a repair).");
    m.attr("BOOST_VERSION") = BOOST_LIB_VERSION;
}
