"""Type stub of the compiled native core (medialedit/_native/src/*.cpp)."""

import numpy as np

BOOST_VERSION: str

def voronoi(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, float]]:
    """(vertices, edges, flags, cells, timing) of the segment Voronoi diagram of a[i] -> b[i]."""

def kept_diagram(
    a: np.ndarray, b: np.ndarray, next: np.ndarray, tol: float
) -> tuple:
    """(True, vertices, pieces, piece_sites, curved, bare_counts, timing), or (False, (vertices, edges, flags,
    cells), bare_counts, timing) when the pure checks must decide: the kept, checked part of the diagram."""

def locate(a: np.ndarray, b: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(k,) int8: 1 inside the figure bounded by the segments a[i] -> b[i], 0 outside, -1 unsure."""

def skeleton_graph(
    vertices: np.ndarray, pieces: np.ndarray, piece_sites: np.ndarray, curved: np.ndarray, a: np.ndarray,
    b: np.ndarray, scale: float, sample_tol: float,
) -> tuple[np.ndarray, ...]:
    """(nodes, node_radius, node_degree, edge_nodes, edge_offsets, points, piece_edge, piece_offsets, piece_sites,
    piece_curved): the skeleton's arrays (pixels) from the kept diagram (scaled)."""

def corridors(padded: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(black ends, white ends, (K, 4) table) of the portals of every corridor of a padded 0/1 mask."""

def closed_paths(
    bflat: np.ndarray, wflat: np.ndarray, wp: int, table: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """((P, 2) points, (K + 1,) offsets): the shortest closed path of every corridor."""

def corridor_loops(
    points: np.ndarray, offsets: np.ndarray, white: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, bool, np.ndarray]:
    """(loop points (L, 2), loop offsets, loop path, loop sign, boxes (B, 4), box path, certified, hole owners):
    the loops of area of every closed path, the boxes of what each lost, whether no lattice point lies on two
    loops (nor twice on one) and no path gave two loops, and then the outer loop of every hole (-1 for none and
    for the outer loops; empty when not certified)."""

def polygon_rings(
    points: np.ndarray, offsets: np.ndarray, sign: np.ndarray, owner: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(xy (L, 2) float64, ring of each point, polygon of each ring): the certified loops as polygon rings, each
    outer loop followed by its holes in loop order."""

def distinct(flat: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> int:
    """How many distinct values the ranges flat[starts[i]:ends[i]] hold, all together."""

def chains(
    n_vertices: int, pieces: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(node_vertex, edge_nodes, piece_order, piece_flip, edge_piece_offsets) of the pieces' chains."""

def box_pairs(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The pairs (i, j), i < j, of closed boxes lo[i]..hi[i] that overlap or touch, sorted by (i, j)."""

def integer_input(coords: np.ndarray, sizes: np.ndarray, ring_poly: np.ndarray) -> tuple:
    """(0, vertices, next, ring, polygon, ring_polygon) of integer-valued rings (with their closing repeats) that
    pass the exact segment checks unsplit after cleaning and orienting; (1,) when no ring is usable; (2,) when
    the Python steps must split or repair."""

def mask_corridors(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``corridors`` of the (h, w) 0/1 mask padded with one background pixel all round, in that padded frame,
    read from the mask itself (no padded copy)."""
