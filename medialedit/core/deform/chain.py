"""A chain of joints along one branch, cut in one pass: what a bend and a reach turn.

The joints J_0, J_1, ..., J_n-1 lie one after another on a branch of the skeleton, each further along than the
one before, so the part beyond each joint holds the part beyond the next. The figure is cut once, on the
current skeleton: the rest before J_0, the links L_i between J_i-1 and J_i, the tip beyond the last joint, and
every joint's inscribed disk D_i. Turning joint J_i by a_i (degrees, counter-clockwise on screen) moves link
L_i+1 and everything after it rigidly, so the link L_m moves by the composite G_m = rot(J_0, a_0) o ... o
rot(J_m-1, a_m-1) of the turns before it, and each disk D_i moves with the links on both sides of it (its centre
is fixed by its own turn). The new figure is the union of all the pieces in their new places, made once.

For rendering, the same motion is the sequence of single rotations taken from the far end: turning J_n-1 first,
then J_n-2 (whose part now holds the turned tip), ..., J_0 last. Each joint is still where it was when its turn
comes, its rest is the figure before it (nothing there moved yet) and its moving part is everything beyond it
as the turns further out left it; :meth:`ChainCut.singles` gives those rotations as :class:`Cut` values, so the
texture is mapped back through every joint with the angle blended inside its disk, as for one rotation.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles are degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

from medialedit.core.deform.cut import DISK_CHORD_ERROR, Cut, _disk_through, _thinned, cut_fragment
from medialedit.core.deform.fragment import tangent_direction
from medialedit.core.deform.joint import MIN_JOINT_RADIUS, Joint, check_finite, corner_message, loop_message
from medialedit.core.deform.split import split_at
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Skeleton
from medialedit.core.shape import Figure, disk, normalize_figure, polygonal_part, rotate_geometry, rotation_matrix

#: Angles, one per joint of a chain (degrees): a sequence or an array.
Angles = Sequence[float] | np.ndarray
#: An affine map x -> M x + t of the plane, as (M (2, 2), t (2,)).
Affine = tuple[np.ndarray, np.ndarray]


@dataclass(frozen=True, eq=False)
class ChainCut:
    """The figure cut at a chain of joints along one branch; made by :func:`cut_chain`.

    Parameters
    ----------
    joints : tuple of Joint
        J_0 .. J_n-1, each further along the branch than the one before, with the side that leads on.
    centres : ndarray (n, 2)
        The joints' points, in pixels.
    radii : ndarray (n,)
        Their inscribed radii, in pixels.
    tangents : ndarray (n, 2, 2)
        For each joint, the tangent points C1, C2 of its side.
    directions : ndarray (n, 2)
        For each joint, the unit vector into the part beyond it (the bisector of its radii to C1, C2).
    disks : tuple of Polygon
        D_0 .. D_n-1, the joints' inscribed disks (chord error :data:`DISK_CHORD_ERROR`).
    rest : BaseGeometry
        The figure before J_0 (what stays).
    moving : BaseGeometry
        Everything beyond J_0, in its place before the turn.
    links : tuple of BaseGeometry
        L_1 .. L_n-1: L_i lies between J_i-1 and J_i.
    tip : BaseGeometry
        Everything beyond the last joint.
    """

    joints: tuple[Joint, ...]
    centres: np.ndarray = field(repr=False)
    radii: np.ndarray = field(repr=False)
    tangents: np.ndarray = field(repr=False)
    directions: np.ndarray = field(repr=False)
    disks: tuple[Polygon, ...] = field(repr=False)
    rest: BaseGeometry = field(repr=False)
    moving: BaseGeometry = field(repr=False)
    links: tuple[BaseGeometry, ...] = field(repr=False)
    tip: BaseGeometry = field(repr=False)

    def __post_init__(self) -> None:
        # what every preview frame unites: the rest with the first disk, and each link with its far disk
        base = shapely.union(self.rest, self.disks[0])
        shapely.prepare(base)
        pieces = tuple(shapely.union(link, d) for link, d in zip(self.links, self.disks[1:], strict=True))
        object.__setattr__(self, "_base", base)
        object.__setattr__(self, "_pieces", pieces)

    @property
    def size(self) -> int:
        """The number of joints n."""
        return len(self.joints)

    def check_angles(self, angles: Angles) -> np.ndarray:
        """The per-joint angles checked: one finite number per joint.

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        ndarray (n,)
            The angles as floats.

        Raises
        ------
        DeformationError
            For a wrong count or a value that is not a finite number.
        """
        values = list(angles)
        if len(values) != self.size:
            raise DeformationError(f"a chain of {self.size} joints needs {self.size} angles, got {len(values)}")
        check_finite(*values, what="angles")
        return np.asarray(values, dtype=float)

    def frames(self, angles: Angles) -> list[Affine]:
        """The rigid motions G_0 .. G_n of the pieces: G_0 the rest's (identity), G_m link m's, G_n the tip's.

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        list of (ndarray (2, 2), ndarray (2,))
            n + 1 affine maps x -> M x + t.
        """
        a = self.check_angles(angles)
        m, t = np.eye(2), np.zeros(2)
        out = [(m, t)]
        for i in range(self.size):
            r = rotation_matrix(float(a[i]))
            j = self.centres[i]
            m, t = m @ r, m @ j - m @ r @ j + t  # G o rot(J_i, a_i)
            out.append((m, t))
        return out

    def figure_at(self, angles: Angles) -> BaseGeometry:
        """The preview figure with every joint turned by its angle: one union of the moved pieces.

        Valid but not normalized (see :meth:`result`).

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        BaseGeometry
            The polygons of the bent figure.
        """
        g = self.frames(angles)
        parts = [self._base]  # type: ignore[attr-defined]
        parts += [_moved(p, g[i + 1]) for i, p in enumerate(self._pieces)]  # type: ignore[attr-defined]
        parts.append(_moved(self.tip, g[-1]))
        out = _union(parts)
        return out if out.geom_type in ("Polygon", "MultiPolygon") else polygonal_part(out)

    def result(self, angles: Angles) -> Figure:
        """The new figure after turning every joint by its angle, made a clean figure.

        As :meth:`figure_at`, but each disk gets the corners where the radii to its tangent points meet the
        circle, in both neighbouring links' places (as :meth:`Cut.result` does for one joint), and the union is
        normalized and thinned.

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        Figure
            The union of the rest, the moved links, the moved tip and every disk, normalized and thinned.
        """
        a = self.check_angles(angles)
        g = self.frames(a)
        parts: list[BaseGeometry] = [self.rest]
        for i in range(self.size):
            c = self.tangents[i]
            turned = (c - self.centres[i]) @ rotation_matrix(float(a[i])).T + self.centres[i]
            full = _disk_through(self.disks[i], tuple(self.centres[i]), float(self.radii[i]), np.vstack([c, turned]))
            parts.append(_moved(full, g[i]))
            if i:
                parts.append(_moved(self.links[i - 1], g[i]))
        parts.append(_moved(self.tip, g[-1]))
        return _thinned(normalize_figure(_union(parts)))

    def singles(self, angles: Angles) -> list[tuple[Cut, float]]:
        """The same motion as single rotations from the far end: (cut, angle) for J_n-1 first, J_0 last.

        Each cut is of the figure as the rotations before it left it: its rest is the figure before the joint,
        its moving part everything beyond it, its joint where it was.

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        list of (Cut, float)
            n rotations, in the order they are applied.
        """
        a = self.check_angles(angles)
        rests = [self.rest]
        for link in self.links:
            rests.append(shapely.union(rests[-1], link))
        moving = self.tip
        out: list[tuple[Cut, float]] = []
        for i in range(self.size - 1, -1, -1):
            centre = (float(self.centres[i, 0]), float(self.centres[i, 1]))
            d = (float(self.directions[i, 0]), float(self.directions[i, 1]))
            cut = Cut(self.joints[i], moving, rests[i], self.disks[i], centre, float(self.radii[i]),
                      self.tangents[i], d, None)
            out.append((cut, float(a[i])))
            if i:
                turned = rotate_geometry(moving, centre, float(a[i])) if a[i] else moving
                moving = shapely.union(self._pieces[i - 1], turned)  # type: ignore[attr-defined]
        return out

    def pose(self, angles: Angles) -> ChainPose:
        """The chain with its angles, as a history step keeps it (see :class:`ChainPose`).

        Parameters
        ----------
        angles : sequence of float
            a_0 .. a_n-1 in degrees, counter-clockwise on screen.

        Returns
        -------
        ChainPose
            The chain and the checked angles.
        """
        return ChainPose(self, tuple(float(v) for v in self.check_angles(angles)))


@dataclass(frozen=True, eq=False)
class ChainPose:
    """A chain cut with one angle per joint: what a bend or reach step applied, and what rendering maps through.

    Parameters
    ----------
    chain : ChainCut
        The cut.
    angles : tuple of float
        a_0 .. a_n-1 in degrees, counter-clockwise on screen.
    """

    chain: ChainCut
    angles: tuple[float, ...]

    @property
    def centre(self) -> tuple[float, float]:
        """The first joint's centre, in pixels."""
        return float(self.chain.centres[0, 0]), float(self.chain.centres[0, 1])

    @property
    def radius(self) -> float:
        """The first joint's inscribed radius, in pixels."""
        return float(self.chain.radii[0])

    def singles(self) -> list[tuple[Cut, float]]:
        """The single rotations of this pose from the far end (see :meth:`ChainCut.singles`).

        Returns
        -------
        list of (Cut, float)
            One (cut, angle) per joint, J_n-1 first.
        """
        return self.chain.singles(self.angles)


def cut_chain(skeleton: Skeleton, joints: Sequence[Joint]) -> ChainCut:
    """Cut the skeleton's figure at every joint of a chain, in one pass: each cut inside the previous part.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton; its figure is what is cut.
    joints : sequence of Joint
        J_0 .. J_n-1 (n >= 1) along one branch, each beyond the one before, each with the side that leads on.

    Returns
    -------
    ChainCut
        The pieces, ready to turn.

    Raises
    ------
    DeformationError
        When a joint lies on a loop around a hole, has (almost) zero radius, or its cut does not separate the
        part beyond the previous joint.
    """
    joints = tuple(joints)
    if not joints:
        raise DeformationError("a chain needs at least one joint")
    first = cut_fragment(skeleton, joints[0])
    centres, radii = [first.centre], [first.radius]
    tangents, directions = [np.asarray(first.tangents, dtype=float)], [first.direction]
    disks, links = [first.disk], []
    part = first.moving
    for joint in joints[1:]:
        p = joint.point
        x, y, r = float(p.x), float(p.y), float(p.r)
        if skeleton.walk(p, joint.side).returned:
            raise DeformationError(loop_message(x, y))
        if r < MIN_JOINT_RADIUS:
            raise DeformationError(corner_message(x, y, r))
        c = np.asarray(joint.side.tangents, dtype=float).reshape(2, 2)
        d = tangent_direction(skeleton, p, joint.side)
        try:
            moving, link, bisector = split_at(part, (x, y), r, c[0], c[1], d)
        except DeformationError as err:
            raise DeformationError(f"the chain cannot be cut at ({x:.1f}, {y:.1f}): {err}") from None
        centres.append((x, y))
        radii.append(r)
        tangents.append(c)
        directions.append((float(bisector[0]), float(bisector[1])))
        disks.append(disk((x, y), r, chord_error=DISK_CHORD_ERROR))
        links.append(_clean(link))
        part = moving
    return ChainCut(
        joints, np.asarray(centres, dtype=float), np.asarray(radii, dtype=float), np.asarray(tangents),
        np.asarray(directions, dtype=float), tuple(disks), first.rest, first.moving, tuple(links), _clean(part),
    )


#: Vertices of a piece closer than this (px) are one: a turned piece with a near-zero side may cross itself.
REPEAT_TOLERANCE = 1e-6


def _clean(geom: BaseGeometry) -> BaseGeometry:
    """A piece without near-repeated vertices, made valid if that broke it."""
    out = shapely.remove_repeated_points(geom, REPEAT_TOLERANCE)
    return out if out.is_valid else polygonal_part(shapely.make_valid(out))


def _union(parts: list[BaseGeometry]) -> BaseGeometry:
    """The union of the moved pieces; pieces that turning left (barely) invalid are repaired when GEOS objects."""
    try:
        return shapely.union_all(parts)
    except shapely.errors.GEOSException:
        return shapely.union_all([p if p.is_valid else polygonal_part(shapely.make_valid(p)) for p in parts])


def _moved(geom: BaseGeometry, frame: Affine) -> BaseGeometry:
    """``geom`` under the affine map (M, t); the geometry itself for the identity."""
    m, t = frame
    if np.array_equal(m, np.eye(2)) and not t.any():
        return geom
    return shapely.transform(geom, lambda pts: pts @ m.T + t)


__all__ = ["ChainCut", "ChainPose", "cut_chain"]
