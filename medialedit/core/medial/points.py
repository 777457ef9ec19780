"""The points and directions of a skeleton, as values: a point of the skeleton, a way to leave it, and the
fragment a walk from it cuts off. They compare by value, so that the same place or direction found twice is equal.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class SkeletonPoint:
    """A point of the skeleton: a node, or a point inside an edge.

    Parameters
    ----------
    x, y : float
        The point, in pixels.
    r : float
        The radius of its maximal circle.
    node : int or None
        The node number when it is a node.
    edge, piece : int or None
        The edge and piece it lies inside, when it is not a node.
    distance : float
        Its distance from the query point that found it.
    tangents : ndarray (K, 2)
        The points where its circle touches the boundary (the feet of the perpendiculars onto ``sites``).
    sites : tuple of int
        The sites its circle touches.
    """

    x: float
    y: float
    r: float
    node: int | None
    edge: int | None
    piece: int | None
    distance: float
    tangents: np.ndarray
    sites: tuple[int, ...]

    @property
    def xy(self) -> np.ndarray:
        """The point as an array (x, y)."""
        return np.array([self.x, self.y])

    def _key(self) -> tuple:
        return (self.node, self.edge, self.x, self.y)

    def __eq__(self, other: object) -> bool:
        """The same place of the skeleton: the same vertex, or the same point inside the same edge."""
        return isinstance(other, SkeletonPoint) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, eq=False)
class Side:
    """A direction to leave a skeleton point: along ``edge`` towards node ``towards``.

    Parameters
    ----------
    edge : int
        The edge followed.
    towards : int
        The node the side leads to.
    sites : (int, int)
        The two sites generating the piece at the point on that side, ordered (left, right) as seen travelling
        in this direction in (x, y) numbers (on screen, with y down, left and right swap).
    tangents : ndarray (2, 2)
        The feet of the perpendiculars from the point onto ``sites``, in the same order.
    forward : bool, default True
        True when the direction follows the edge's samples (from u to v); it tells the two directions of a
        loop edge apart.
    """

    edge: int
    towards: int
    sites: tuple[int, int]
    tangents: np.ndarray
    forward: bool = True

    def _key(self) -> tuple:
        return (int(self.edge), int(self.towards), bool(self.forward))

    def __eq__(self, other: object) -> bool:
        """The same direction along the same edge (a loop edge has two)."""
        return isinstance(other, Side) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


@dataclass(frozen=True, eq=False)
class Walk:
    """The depth-first walk of docs/method.md step 3.3 (the fragment cut off at a point on one side).

    Parameters
    ----------
    edges : ndarray (k,) int
        The whole edges of the fragment.
    partial_edge : int or None
        The edge the point lies inside, when it does (only its part on the side's end belongs to the fragment).
    nodes : ndarray int
        The nodes reached (the point's own node is not among them).
    returned : bool
        The walk came back to the point (it lies on a loop around a hole).
    """

    edges: np.ndarray
    partial_edge: int | None
    nodes: np.ndarray
    returned: bool
