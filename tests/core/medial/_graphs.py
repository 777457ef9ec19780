"""Small multigraphs for the walk tests (medialedit.core.medial.walk): the parts of a skeleton a walk reads, random
ones (loops, parallel edges, several components), and a breadth-first oracle that shares no code with the walks."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np
from hypothesis import strategies as st

from medialedit.core.medial import SkeletonPoint
from medialedit.core.medial.graph import incidence


@dataclass(eq=False)
class Graph:
    """The parts of a skeleton that a walk reads."""

    edge_nodes: np.ndarray
    n_nodes: int
    _incidence: tuple = field(init=False)

    def __post_init__(self) -> None:
        self._incidence = incidence(self.n_nodes, self.edge_nodes[:, 0], self.edge_nodes[:, 1])


def oracle(en: np.ndarray, n: int, e: int, far: int, blocked: int) -> tuple[np.ndarray, bool]:
    """Breadth-first from ``far``, never entering ``blocked``, never taking ``e``: (the nodes reached, whether an
    edge led back to ``blocked``)."""
    seen = np.zeros(n, dtype=bool)
    seen[far] = True
    queue, returned = deque([far]), False
    while queue:
        k = queue.popleft()
        for f in range(len(en)):
            if f == e or k not in (en[f, 0], en[f, 1]):
                continue
            m = en[f, 1] if en[f, 0] == k else en[f, 0]
            if m == blocked:
                returned = True
            elif not seen[m]:
                seen[m] = True
                queue.append(m)
    return seen, returned


def graphs(max_nodes: int) -> st.SearchStrategy[Graph]:
    """Random multigraphs of 2 to ``max_nodes`` nodes and up to three edges per node (loops and repeats too)."""

    @st.composite
    def draw_graph(draw):
        n = draw(st.integers(2, max_nodes))
        pairs = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), min_size=1, max_size=3 * n))
        return Graph(np.array(pairs, dtype=np.int64).reshape(-1, 2), n)

    return draw_graph()


def node_point(k: int) -> SkeletonPoint:
    """A joint at node k (a walk reads only its node)."""
    return SkeletonPoint(x=float(k), y=0.0, r=1.0, node=k, edge=None, piece=None, distance=0.0,
                         tangents=np.zeros((0, 2)), sites=())


def point_inside(e: int) -> SkeletonPoint:
    """A joint inside edge e (a walk reads only its edge)."""
    return SkeletonPoint(x=0.5, y=0.25, r=1.0, node=None, edge=e, piece=e, distance=0.0,
                         tangents=np.zeros((2, 2)), sites=(0, 0))
