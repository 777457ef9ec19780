"""The history of an edit: rotations as the user gave them, the steps they made, and how steps stay compact.

A long session must not hold a full skeleton per step (about 0.5 MB each on the hand, 0.6 GB after 1000
rotations). A :class:`Step` keeps its rotation, its cut (what rendering needs: the motion's centre, radius,
tangent points, direction and parts) and the figure it produced; its skeleton is held through a
:class:`SkeletonCell`, which builds it from the figure on first use and then keeps it only weakly. The document
keeps the last few skeletons it used alive (:data:`KEEP_SKELETONS`); any other is built again on demand. Building
is deterministic, so a skeleton built again equals the first one array for array, and undo and redo still give
exactly the same figure object back.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import math
import threading
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from shapely.errors import GEOSException

from medialedit.core.deform import Cut
from medialedit.core.errors import DeformationError, shorten
from medialedit.core.medial import Skeleton, build_skeleton
from medialedit.core.shape import MAX_COORDINATE, Figure, rotate_geometry, rotate_points, wrap_angle

if TYPE_CHECKING:
    from medialedit.core.deform import ChainPose
    from medialedit.core.edit.operations import Bend, Reach

#: How many of the skeletons it used last a document keeps alive (the others are built again on demand).
KEEP_SKELETONS = 8


@dataclass(frozen=True)
class Rotation:
    """One rotation as the user gave it: a joint, a side of it, and an angle.

    What it turns is decided by :func:`~medialedit.core.deform.resolve_joint` on the document's skeleton at
    the time it is applied, so a session replays the same clicks and gets the same result.

    Parameters
    ----------
    x, y : float
        The click that names the joint, in pixels.
    tx, ty : float
        The target that names the side (the side whose fragment lies nearest to it).
    angle : float
        The angle in degrees, counter-clockwise on screen.
    snap : float, default 4.0
        The snap radius (px) of the joint search at (x, y); 0 names the skeleton point at (x, y) exactly (the
        editor's pick on the shown skeleton). Sessions store it only when it is not the default.

    Raises
    ------
    DeformationError
        For NaN, infinite or non-numeric values, coordinates beyond ``MAX_COORDINATE`` px, a negative snap.
    """

    x: float
    y: float
    tx: float
    ty: float
    angle: float
    snap: float = 4.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "tx", "ty", "angle", "snap"):
            value = getattr(self, name)
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise DeformationError(f"rotation {name} must be a number, got {shorten(value)}") from None
            except OverflowError:
                raise DeformationError(f"rotation {name} is beyond the float range: {shorten(value)}") from None
            if not math.isfinite(number):
                raise DeformationError(f"rotation {name} must be a finite number, got {shorten(value)}")
            if name != "angle" and abs(number) > MAX_COORDINATE:
                raise DeformationError(
                    f"rotation {name} must lie within +-{MAX_COORDINATE:,.0f} px, got {shorten(value)}"
                )
            if name == "snap" and number < 0:
                raise DeformationError(f"rotation snap must not be negative, got {shorten(value)}")
            object.__setattr__(self, name, number)

    def as_dict(self) -> dict[str, float]:
        """The rotation as a JSON-ready dict, as sessions store it.

        Returns
        -------
        dict
            ``{"x", "y", "tx", "ty", "angle"}`` to floats, and ``"snap"`` when it is not the default.
        """
        out = {"x": self.x, "y": self.y, "tx": self.tx, "ty": self.ty, "angle": self.angle}
        if self.snap != 4.0:
            out["snap"] = self.snap
        return out


class SkeletonCell:
    """A figure and its full skeleton, built on first use and held weakly after that (or strongly if asked).

    Parameters
    ----------
    figure : Figure
        The figure.
    skeleton : Skeleton or None, default None
        Its skeleton when already built.
    strong : bool, default False
        Hold the skeleton for good (the initial state of a document).
    """

    __slots__ = ("__weakref__", "_held", "_ref", "figure")

    def __init__(self, figure: Figure, skeleton: Skeleton | None = None, *, strong: bool = False) -> None:
        self.figure = figure
        self._ref = weakref.ref(skeleton) if skeleton is not None else None
        # a strong cell keeps its skeleton alive for good
        self._held = self.skeleton() if strong else None

    def skeleton(self) -> Skeleton:
        """The skeleton: the one held when it is still alive, otherwise built again from the figure.

        Returns
        -------
        Skeleton
            The full skeleton of :attr:`figure`.
        """
        held = self._ref() if self._ref is not None else None
        if held is None:
            held = build_skeleton(self.figure)
            self._ref = weakref.ref(held)
        return held


class Step:
    """One applied rotation and what it produced; rendering maps pixels back through the steps.

    Read-only. The skeleton is not stored with the step but built on demand (see the module docstring).

    Parameters
    ----------
    rotation : Rotation, Bend or Reach
        The operation as given (:mod:`medialedit.core.edit.operations` for the chained ones).
    cut : Cut or ChainPose
        The cut of the previous figure; for a bend or a reach, the chain cut with its angles.
    angle : float
        The angle applied, wrapped into (-180, 180] (a bend's total angle; a reach's two turns summed).
    figure : Figure
        The new figure.
    skeleton : Skeleton or None, default None
        Its full skeleton when already built (held weakly).
    cell : SkeletonCell or None, default None
        A cell to share with another step of the same figure (then ``figure`` must be that cell's figure and
        ``skeleton`` is ignored).
    """

    __slots__ = ("_angle", "_cell", "_cut", "_rotation")

    def __init__(
        self,
        rotation: Rotation | Bend | Reach,
        cut: Cut | ChainPose,
        angle: float,
        figure: Figure,
        skeleton: Skeleton | None = None,
        *,
        cell: SkeletonCell | None = None,
    ) -> None:
        if cell is not None and cell.figure is not figure:
            raise ValueError("a shared skeleton cell must hold the step's figure")
        self._rotation = rotation
        self._cut = cut
        self._angle = float(angle)
        self._cell = cell if cell is not None else SkeletonCell(figure, skeleton)

    @property
    def rotation(self) -> Rotation | Bend | Reach:
        """The rotation as given."""
        return self._rotation

    @property
    def cut(self) -> Cut | ChainPose:
        """The cut of the previous figure."""
        return self._cut

    @property
    def angle(self) -> float:
        """The angle applied, in (-180, 180] degrees."""
        return self._angle

    @property
    def figure(self) -> Figure:
        """The new figure."""
        return self._cell.figure

    @property
    def skeleton(self) -> Skeleton:
        """The new figure's full skeleton (built again when no one holds it any more)."""
        return self._cell.skeleton()

    @property
    def cell(self) -> SkeletonCell:
        """The figure with its skeleton on demand."""
        return self._cell

    def __repr__(self) -> str:
        return f"Step({self._rotation!r}, angle={self._angle!r})"


def rotation_step(rotation: Rotation, cut: Cut, angle: float, keeper: SkeletonKeeper) -> Step:
    """The step of turning ``cut``'s part by ``angle``: the thinned union (:meth:`Cut.result`) and its skeleton.

    Parameters
    ----------
    rotation : Rotation
        The rotation as given.
    cut : Cut
        The cut of the current figure.
    angle : float
        The angle, wrapped into (-180, 180].
    keeper : SkeletonKeeper
        The document's keeper of recent skeletons.

    Returns
    -------
    Step
        The new step.

    Raises
    ------
    DeformationError
        When the geometry engine fails on the union.
    """
    try:
        figure = cut.result(angle)
        skeleton = build_skeleton(figure)
    except GEOSException as err:
        raise DeformationError(f"the rotation at ({rotation.x:.1f}, {rotation.y:.1f}) failed: {err}") from None
    return Step(rotation, cut, angle, figure, keeper.hold(skeleton))


def undoing_step(applied: list[Step], initial: SkeletonCell, rotation: Rotation, angle: float) -> Step | None:
    """The step that turns the last applied step's part back, or None when ``rotation`` is not that.

    It is that when the click lies within the last joint's disk, the target nearer the turned part than the
    rest, and the angles sum to zero (within 1e-9 degrees). The step then turns that part back around the same
    joint, and its figure is exactly the state before the last step, sharing that state's skeleton.

    Parameters
    ----------
    applied : list of Step
        The applied steps, in order (none: there is nothing to undo).
    initial : SkeletonCell
        The state before the first step.
    rotation : Rotation
        The rotation being applied.
    angle : float
        Its angle, wrapped into (-180, 180].

    Returns
    -------
    Step or None
        The undoing step, or None.
    """
    import shapely

    if not applied:
        return None
    last = applied[-1]
    cut = last.cut
    if not isinstance(cut, Cut):  # a bend or a reach is undone by undo, not by a rotation
        return None
    if not isinstance(cut, Cut) or abs(wrap_angle(angle + last.angle)) > 1e-9 or cut.tangents is None:
        return None  # a bend or a reach (another kind of cut) is not undone by a rotation
    if math.dist((rotation.x, rotation.y), cut.centre) > cut.radius:
        return None
    turned = rotate_geometry(cut.moving, cut.centre, last.angle)
    target = shapely.Point(rotation.tx, rotation.ty)
    if turned.distance(target) >= cut.rest.distance(target):
        return None
    d = rotate_points(np.asarray([cut.direction], dtype=float), (0.0, 0.0), last.angle)[0]
    back = Cut(
        cut.joint, turned, cut.rest, cut.disk, cut.centre, cut.radius,
        rotate_points(np.asarray(cut.tangents, dtype=float), cut.centre, last.angle),
        (float(d[0]), float(d[1])), getattr(cut, "_base", None),
    )
    before = applied[-2].cell if len(applied) >= 2 else initial
    return Step(rotation, back, angle, before.figure, cell=before)


class SkeletonKeeper:
    """The last few skeletons a document and its snapshots used, held strongly so that they are not built again.

    One keeper is shared by a document and every snapshot made from it (the editor keeps a snapshot per undo
    entry): however many documents there are, only :attr:`size` skeletons are held. Safe to use from several
    threads.

    Parameters
    ----------
    size : int, default KEEP_SKELETONS
        How many to hold.
    """

    __slots__ = ("_held", "_lock", "size")

    def __init__(self, size: int = KEEP_SKELETONS) -> None:
        self.size = int(size)
        self._held: list[Skeleton] = []
        self._lock = threading.Lock()

    def hold(self, skeleton: Skeleton) -> Skeleton:
        """Hold ``skeleton`` as the most recent one, dropping the oldest beyond :attr:`size`.

        Parameters
        ----------
        skeleton : Skeleton
            The skeleton just used.

        Returns
        -------
        Skeleton
            ``skeleton`` itself.
        """
        with self._lock:
            held = self._held
            if held and held[-1] is skeleton:
                return skeleton
            self._held = [s for s in held if s is not skeleton][-(self.size - 1) :] if self.size > 1 else []
            self._held.append(skeleton)
        return skeleton


__all__ = ["KEEP_SKELETONS", "Rotation", "SkeletonCell", "SkeletonKeeper", "Step", "rotation_step", "undoing_step"]
