"""Type stub of the compiled native core (medialedit/_native/src/*.cpp)."""

import numpy as np

BOOST_VERSION: str

def voronoi(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, float]]:
    """(vertices, edges, flags, cells, timing) of the segment Voronoi diagram of a[i] -> b[i]."""

def corridors(padded: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(black ends, white ends, (K, 4) table) of the portals of every corridor of a padded 0/1 mask."""

def closed_paths(
    bflat: np.ndarray, wflat: np.ndarray, wp: int, table: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """((P, 2) points, (K + 1,) offsets): the shortest closed path of every corridor."""
