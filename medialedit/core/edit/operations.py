"""The chained operations beside :class:`~medialedit.core.edit.history.Rotation`: a bend along a limb and a reach.

A :class:`Bend` turns the skeleton from a joint J to an end point E as a chain of short links
(:mod:`medialedit.core.deform.bend`); a :class:`Reach` turns two joints so that the limb's end meets a target
(:mod:`medialedit.core.deform.reach`). Each is one operation: one step of the history (one undo) and one entry of
a session, where it carries a ``"kind"`` (``"bend"`` or ``"reach"``); an entry without one is a rotation, so
older sessions load unchanged. :func:`begin_bend` and :func:`begin_reach` make the cut that applying would make
and keep it on the document, so an editor's drag previews with ``figure_at`` and its release does not cut again.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from shapely.errors import GEOSException

from medialedit.core.deform import MAX_BEND, BendCut, ReachCut, bend_links, cut_bend, cut_reach
from medialedit.core.edit.history import Rotation, Step
from medialedit.core.errors import DeformationError, MedialEditError, shorten
from medialedit.core.medial import build_skeleton
from medialedit.core.shape import MAX_COORDINATE

if TYPE_CHECKING:
    from medialedit.core.edit.document import EditDocument

#: The largest number of links a bend operation may ask for.
MAX_BEND_LINKS = 256


def _check_numbers(op: object, names: tuple[str, ...], what: str, angles: tuple[str, ...] = ()) -> None:
    """Make the named fields floats, refusing non-numbers, non-finite values and coordinates out of range."""
    for name in names:
        value = getattr(op, name)
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise DeformationError(f"{what} {name} must be a number, got {shorten(value)}") from None
        except OverflowError:
            raise DeformationError(f"{what} {name} is beyond the float range: {shorten(value)}") from None
        if not math.isfinite(number):
            raise DeformationError(f"{what} {name} must be a finite number, got {shorten(value)}")
        if name not in angles and abs(number) > MAX_COORDINATE:
            raise DeformationError(f"{what} {name} must lie within +-{MAX_COORDINATE:,.0f} px, got {shorten(value)}")
        if name == "snap" and number < 0:
            raise DeformationError(f"{what} snap must not be negative, got {shorten(value)}")
        object.__setattr__(op, name, number)


@dataclass(frozen=True)
class Bend:
    """A bend along a limb as the user gave it: a joint, an end point further along, a total angle.

    Parameters
    ----------
    x, y : float
        The click that names the joint J, in pixels.
    ex, ey : float
        The click that names the end point E on the same branch (also the side of J that turns).
    angle : float
        The total angle in degrees, counter-clockwise on screen (at most 360 either way).
    k : int or None, default None
        The number of links; None: :func:`~medialedit.core.deform.bend_links` of the angle (at least 8, no turn
        above 5 degrees). Sessions store it only when given.
    snap : float, default 4.0
        The snap radius (px) of the joint search, as for a rotation.

    Raises
    ------
    DeformationError
        For values that are not finite numbers, coordinates out of range, an angle beyond 360 degrees, or a k
        that is not a whole number of links from 1 to :data:`MAX_BEND_LINKS`.
    """

    x: float
    y: float
    ex: float
    ey: float
    angle: float
    k: int | None = None
    snap: float = 4.0

    def __post_init__(self) -> None:
        _check_numbers(self, ("x", "y", "ex", "ey", "angle", "snap"), "bend", angles=("angle",))
        if abs(self.angle) > MAX_BEND:
            raise DeformationError(f"a bend turns at most {MAX_BEND:g} degrees either way, got {self.angle:g}")
        k = self.k
        if k is not None:
            if isinstance(k, bool) or not isinstance(k, int | float) or k != int(k) or not 1 <= k <= MAX_BEND_LINKS:
                raise DeformationError(f"bend k must be a whole number of links from 1 to {MAX_BEND_LINKS}, "
                                       f"got {shorten(k)}")
            object.__setattr__(self, "k", int(k))

    @property
    def links(self) -> int:
        """The number of links this bend uses (``k``, or the default for its angle)."""
        return self.k if self.k is not None else bend_links(self.angle)

    def as_dict(self) -> dict[str, Any]:
        """The bend as a JSON-ready dict, as sessions store it.

        Returns
        -------
        dict
            ``{"kind": "bend", "x", "y", "ex", "ey", "angle"}``, and ``"k"`` and ``"snap"`` when given.
        """
        out: dict[str, Any] = {"kind": "bend", "x": self.x, "y": self.y, "ex": self.ex, "ey": self.ey,
                               "angle": self.angle}
        if self.k is not None:
            out["k"] = self.k
        if self.snap != 4.0:
            out["snap"] = self.snap
        return out

    def make_step(self, doc: EditDocument) -> Step | None:
        """The history step of this bend on the document's current figure (None for a zero angle).

        Parameters
        ----------
        doc : EditDocument
            The document (not changed).

        Returns
        -------
        Step or None
            The step: the bend, its pose, the new figure and skeleton.

        Raises
        ------
        SkeletonError, DeformationError
            When a click is far from the skeleton or the bend is refused.
        """
        if self.angle == 0.0:
            return None
        cut = begin_bend(doc, self.x, self.y, self.ex, self.ey, self.links, self.snap)
        return _step(doc, self, cut.pose(self.angle), lambda: cut.result(self.angle), self.angle, (self.x, self.y))


@dataclass(frozen=True)
class Reach:
    """A reach with two joints as the user gave it: the shoulder, the elbow further along, and a target.

    Parameters
    ----------
    x1, y1 : float
        The click that names the first joint J1, in pixels.
    x2, y2 : float
        The click that names the second joint J2 on the part beyond J1.
    tx, ty : float
        Where the limb's end (the point beyond J2 farthest from it) should go.
    snap : float, default 4.0
        The snap radius (px) of the joint searches. Sessions store it only when it is not the default.

    Raises
    ------
    DeformationError
        For values that are not finite numbers or coordinates out of range.
    """

    x1: float
    y1: float
    x2: float
    y2: float
    tx: float
    ty: float
    snap: float = 4.0

    def __post_init__(self) -> None:
        _check_numbers(self, ("x1", "y1", "x2", "y2", "tx", "ty", "snap"), "reach")

    def as_dict(self) -> dict[str, Any]:
        """The reach as a JSON-ready dict, as sessions store it.

        Returns
        -------
        dict
            ``{"kind": "reach", "x1", "y1", "x2", "y2", "tx", "ty"}``, and ``"snap"`` when not the default.
        """
        out: dict[str, Any] = {"kind": "reach", "x1": self.x1, "y1": self.y1, "x2": self.x2, "y2": self.y2,
                               "tx": self.tx, "ty": self.ty}
        if self.snap != 4.0:
            out["snap"] = self.snap
        return out

    def make_step(self, doc: EditDocument) -> Step | None:
        """The history step of this reach on the document's current figure (None when nothing turns).

        Parameters
        ----------
        doc : EditDocument
            The document (not changed).

        Returns
        -------
        Step or None
            The step: the reach, its pose, the new figure and skeleton.

        Raises
        ------
        SkeletonError, DeformationError
            When a click is far from the skeleton or the reach is refused.
        """
        cut = begin_reach(doc, self.x1, self.y1, self.x2, self.y2, self.snap)
        solution = cut.solve(self.tx, self.ty)
        if max(abs(a) for a in solution.angles) < 1e-9:  # the limb's end is there already
            return None
        pose = cut.chain.pose(solution.angles)
        return _step(doc, self, pose, lambda: cut.chain.result(solution.angles), sum(solution.angles),
                     (self.x1, self.y1))


def _step(doc: EditDocument, op: Bend | Reach, pose: Any, make: Any, angle: float, at: tuple[float, float]) -> Step:
    """The step of a chained operation: the figure ``make()`` gives and its skeleton, built once."""
    try:
        figure = make()
        skeleton = build_skeleton(figure)
    except GEOSException as err:
        raise DeformationError(f"the {type(op).__name__.lower()} at ({at[0]:.1f}, {at[1]:.1f}) failed: {err}") from None
    return Step(op, pose, angle, figure, doc._keeper.hold(skeleton))


def _cached(doc: EditDocument, key: tuple, make: Any) -> Any:
    """The cut for ``key`` on the document's current skeleton: the one kept from last time, or ``make(skeleton)``."""
    skeleton = doc.skeleton
    cached = doc._preview
    if cached is not None and cached[0] is skeleton and cached[1] == key:
        return cached[2]
    try:
        cut = make(skeleton)
    except GEOSException as err:
        raise DeformationError(f"the figure cannot be cut there: {err}") from None
    doc._preview = (skeleton, key, cut)
    return cut


def begin_bend(
    doc: EditDocument, x: float, y: float, ex: float, ey: float, k: int | None = None, snap: float = 4.0
) -> BendCut:
    """The bend cut that applying a :class:`Bend` would make; kept on the document for the next call.

    A drag calls it once with the number of links it wants (``bend_links`` of the largest angle it allows), then
    ``figure_at(angle)`` on every frame, and applies ``Bend(x, y, ex, ey, angle, k=cut.k)``, which reuses the cut.

    Parameters
    ----------
    doc : EditDocument
        The document (not changed).
    x, y : float
        The click that names the joint.
    ex, ey : float
        The click that names the end point.
    k : int or None, default None
        The number of links (None: :data:`~medialedit.core.deform.MIN_LINKS`).
    snap : float, default 4.0
        The snap radius of the joint search.

    Returns
    -------
    BendCut
        The cut of the current figure.

    Raises
    ------
    SkeletonError, DeformationError
        As :func:`~medialedit.core.deform.cut_bend` does.
    """
    key = ("bend", float(x), float(y), float(ex), float(ey), k, float(snap))
    return _cached(doc, key, lambda sk: cut_bend(sk, x, y, ex, ey, k, snap=float(snap)))


def begin_reach(doc: EditDocument, x1: float, y1: float, x2: float, y2: float, snap: float = 4.0) -> ReachCut:
    """The reach cut that applying a :class:`Reach` would make; kept on the document for the next call.

    Its ``figure_at(tx, ty)`` is the preview while the mouse moves the target.

    Parameters
    ----------
    doc : EditDocument
        The document (not changed).
    x1, y1 : float
        The click that names the first joint.
    x2, y2 : float
        The click that names the second joint.
    snap : float, default 4.0
        The snap radius of the joint searches.

    Returns
    -------
    ReachCut
        The cut of the current figure and the limb's end.

    Raises
    ------
    SkeletonError, DeformationError
        As :func:`~medialedit.core.deform.cut_reach` does.
    """
    key = ("reach", float(x1), float(y1), float(x2), float(y2), float(snap))
    return _cached(doc, key, lambda sk: cut_reach(sk, x1, y1, x2, y2, snap=float(snap)))


#: The keys an operation of each kind may hold in a session, and those it must hold.
_KEYS = {
    "rotation": ({"x", "y", "tx", "ty", "angle"}, {"snap"}),
    "bend": ({"x", "y", "ex", "ey", "angle"}, {"k", "snap"}),
    "reach": ({"x1", "y1", "x2", "y2", "tx", "ty"}, {"snap"}),
}


def operation_from_dict(op: Any) -> Rotation | Bend | Reach:
    """An operation read back from a session entry: a rotation without ``"kind"``, else the kind named.

    Parameters
    ----------
    op : object
        The entry (a dict of numbers, and ``"kind"`` for a bend or a reach).

    Returns
    -------
    Rotation, Bend or Reach
        The operation.

    Raises
    ------
    DeformationError
        For an entry that is not a dict, an unknown kind, missing or unknown keys, or a bad value.
    """
    if not isinstance(op, dict):
        raise DeformationError("it is broken (not a set of named numbers)")
    fields = dict(op)
    kind = fields.pop("kind", "rotation")
    if not isinstance(kind, str) or kind not in _KEYS:
        raise DeformationError(f"it has an unknown kind {shorten(kind)} (rotation, bend or reach)")
    need, extra = _KEYS[kind]
    if not need <= set(fields) <= need | extra:
        raise DeformationError(f"it is broken (a {kind} has the keys {', '.join(sorted(need))})")
    if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in fields.values()):
        raise DeformationError("it has a non-numeric value")
    cls: Any = {"rotation": Rotation, "bend": Bend, "reach": Reach}[kind]
    try:
        return cls(**fields)
    except MedialEditError:
        raise
    except TypeError as err:  # pragma: no cover - the keys were checked
        raise DeformationError(f"it is broken: {err}") from None


__all__ = ["MAX_BEND_LINKS", "Bend", "Reach", "begin_bend", "begin_reach", "operation_from_dict"]
