"""Bending along a limb: the skeleton from a joint J to an end point E turned as a chain of short links.

The stretch of the full skeleton from J to E (E further along the same branch) is divided by arc length into
k equal links, J_0 = J, J_1, ..., J_k = E. Turning every joint by A / k would put the chain off the arc; turning
J_0 and J_k by A / (2k) and the joints between by A / k makes the links the chords of an arc through the
joints, and the part beyond E ends turned by the total A. k is at least :data:`MIN_LINKS` and large enough that
no turn exceeds :data:`MAX_TURN` degrees (:func:`bend_links`). All the cuts are made on the current skeleton in
one pass (:func:`~medialedit.core.deform.chain.cut_chain`), every joint disk is laid back and the new figure is
one union; its skeleton is built once, after the bend.

The stretch and the joints on it come from :mod:`medialedit.core.deform.stretch`.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform.chain import ChainCut, ChainPose, cut_chain
from medialedit.core.deform.joint import Joint, check_angle, resolve_joint
from medialedit.core.deform.stretch import Stretch, find_stretch, joint_places, snap_end, stretch_joint
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Skeleton, SkeletonPoint
from medialedit.core.shape import Figure

#: The fewest links of a bend.
MIN_LINKS = 8
#: The largest turn (degrees) at one joint of a bend with the default number of links.
MAX_TURN = 5.0
#: The most links of a bend, and the largest total angle (degrees) one bend takes.
MAX_LINKS = 256
MAX_BEND = 360.0
#: A joint placed this close (px) to a node of the stretch moves this far back along it.


def bend_links(angle_deg: float) -> int:
    """The default number of links k for a bend by ``angle_deg``: at least :data:`MIN_LINKS`, turns <= 5 deg.

    Parameters
    ----------
    angle_deg : float
        The total angle of the bend, in degrees.

    Returns
    -------
    int
        ``max(MIN_LINKS, ceil(|angle| / MAX_TURN))``, at most :data:`MAX_LINKS`.
    """
    a = abs(check_angle(angle_deg))
    return int(min(MAX_LINKS, max(MIN_LINKS, math.ceil(a / MAX_TURN - 1e-9))))


def bend_weights(k: int) -> np.ndarray:
    """The share of the total angle at each of the k + 1 joints: 1/(2k) at both ends, 1/k between.

    Parameters
    ----------
    k : int
        The number of links.

    Returns
    -------
    ndarray (k + 1,)
        The shares, summing to 1.
    """
    w = np.full(int(k) + 1, 1.0 / k)
    w[0] = w[-1] = 0.5 / k
    return w


@dataclass(frozen=True, eq=False)
class BendCut:
    """A bend ready to turn: the chain of k + 1 joints from J to E and the share of the angle at each.

    Made by :func:`cut_bend`; a drag previews with :meth:`figure_at` and the release applies :meth:`result`.

    Parameters
    ----------
    chain : ChainCut
        The cut at J_0 .. J_k.
    stretch : Stretch
        The skeleton from J to E.
    weights : ndarray (k + 1,)
        The share of the total angle at each joint (:func:`bend_weights`).
    """

    chain: ChainCut
    stretch: Stretch = field(repr=False)
    weights: np.ndarray = field(repr=False)

    @property
    def k(self) -> int:
        """The number of links."""
        return len(self.weights) - 1

    @property
    def joint(self) -> Joint:
        """J, the first joint."""
        return self.chain.joints[0]

    @property
    def end(self) -> Joint:
        """E, the last joint."""
        return self.chain.joints[-1]

    def angles(self, angle_deg: float) -> np.ndarray:
        """The angle at each joint for a bend by ``angle_deg`` in total.

        Parameters
        ----------
        angle_deg : float
            The total angle in degrees, counter-clockwise on screen (at most :data:`MAX_BEND` either way).

        Returns
        -------
        ndarray (k + 1,)
            The per-joint angles in degrees.

        Raises
        ------
        DeformationError
            For an angle that is not a finite number or beyond :data:`MAX_BEND`.
        """
        a = check_angle(angle_deg)
        if abs(a) > MAX_BEND:
            raise DeformationError(f"a bend turns at most {MAX_BEND:g} degrees either way, got {a:g}")
        return a * self.weights

    def figure_at(self, angle_deg: float) -> BaseGeometry:
        """The preview figure bent by ``angle_deg``: one union of the moved pieces (see ``ChainCut.figure_at``).

        Parameters
        ----------
        angle_deg : float
            The total angle in degrees, counter-clockwise on screen.

        Returns
        -------
        BaseGeometry
            The polygons of the bent figure, valid but not normalized.
        """
        return self.chain.figure_at(self.angles(angle_deg))

    def result(self, angle_deg: float) -> Figure:
        """The new figure bent by ``angle_deg``, normalized and thinned (see ``ChainCut.result``).

        Parameters
        ----------
        angle_deg : float
            The total angle in degrees, counter-clockwise on screen.

        Returns
        -------
        Figure
            The bent figure.
        """
        return self.chain.result(self.angles(angle_deg))

    def pose(self, angle_deg: float) -> ChainPose:
        """The chain with the angles of a bend by ``angle_deg`` (what a history step keeps).

        Parameters
        ----------
        angle_deg : float
            The total angle in degrees, counter-clockwise on screen.

        Returns
        -------
        ChainPose
            The pose.
        """
        return self.chain.pose(self.angles(angle_deg))


def bend_chain(skeleton: Skeleton, joint: Joint, end: SkeletonPoint, k: int) -> tuple[Stretch, list[Joint]]:
    """The stretch from ``joint`` to ``end`` and the k + 1 joints that divide it into k equal links.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    joint : Joint
        J and its side.
    end : SkeletonPoint
        E, on the fragment beyond J (see :func:`snap_end`).
    k : int
        The number of links (at least 1).

    Returns
    -------
    stretch : Stretch
        The skeleton from J to E.
    joints : list of Joint
        J_0 = ``joint``, then J_1 .. J_k, each inside an edge with its forward side.

    Raises
    ------
    DeformationError
        As :func:`find_stretch`, and when the links would be shorter than a pixel.
    """
    stretch = find_stretch(skeleton, joint, end)
    if stretch.length / k < 1.0:
        raise DeformationError(f"the stretch from the joint to the end point is {stretch.length:.1f} px long: too "
                               f"short for {k} links of at least 1 px; pick an end point further along")
    return stretch, [joint] + [stretch_joint(skeleton, stretch, s) for s in joint_places(stretch, k)]


def cut_bend(
    skeleton: Skeleton, x: float, y: float, ex: float, ey: float, k: int | None = None, *, snap: float = 4.0
) -> BendCut:
    """The bend cut for a joint at (x, y) and an end point at (ex, ey) further along the same branch.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton of the current figure.
    x, y : float
        The click that names J (snapped as for a rotation; the side is the one holding E).
    ex, ey : float
        The click that names E.
    k : int or None, default None
        The number of links; None: :data:`MIN_LINKS` (a drag asks for :func:`bend_links` of its largest angle).
    snap : float, default 4.0
        The snap radius of the joint search at (x, y) and of the end point's.

    Returns
    -------
    BendCut
        The cut, ready to turn.

    Raises
    ------
    SkeletonError
        When a click is far from the skeleton.
    DeformationError
        When E is not on the fragment beyond J, the stretch crosses a loop, k is out of range, or a cut fails.
    """
    links = MIN_LINKS if k is None else k
    if isinstance(links, bool) or not isinstance(links, int | np.integer) or not 1 <= int(links) <= MAX_LINKS:
        raise DeformationError(f"a bend has 1 to {MAX_LINKS} links, got {links!r}")
    joint = resolve_joint(skeleton, x, y, ex, ey, snap=snap)
    end = snap_end(skeleton, joint, ex, ey, snap=snap)
    stretch, joints = bend_chain(skeleton, joint, end, int(links))
    return BendCut(cut_chain(skeleton, joints), stretch, bend_weights(int(links)))


__all__ = ["MAX_BEND", "MAX_LINKS", "MAX_TURN", "MIN_LINKS", "BendCut", "bend_chain", "bend_links", "bend_weights",
           "cut_bend"]
