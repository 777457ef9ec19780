"""The chained part of the view model: a bend along a limb (Alt+drag) and a reach with two joints (Reach mode).

Plain Python (no Qt). The cuts come from the core (:func:`~medialedit.core.edit.begin_bend`,
:func:`~medialedit.core.edit.begin_reach`, made once per drag and kept on the document, so the release does not
cut again); every frame asks the core for the preview figure (``figure_at``) and the motions of the pieces
(``ChainCut.frames``). The model only turns mouse positions into a total angle or a target.

A bend runs from the selected joint J to E, the skeleton point nearest the press. Its total angle follows the
mouse about J as a rotation's does, times :data:`BEND_GAIN`: a bend by A turns the chord from J to E by A / 2,
so with a gain of 2 the grabbed end stays on the ray from J to the mouse. Shift snaps the total to 15 degrees.

A reach goes through three stages (:attr:`Chaining.stage`): ``"first"`` (click the shoulder J1), ``"second"``
(click the elbow J2 further along) and ``"target"`` (the limb's end follows the mouse; a click applies).

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
counter-clockwise on screen (y grows down).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from medialedit.core.deform import MAX_BEND, MIN_LINKS, BendCut, ReachCut, Selection, bend_links
from medialedit.core.edit import Bend, Reach, begin_bend, begin_reach
from medialedit.core.errors import DeformationError, SkeletonError
from medialedit.core.medial import Skeleton, SkeletonPoint
from medialedit.core.shape import wrap_angle
from medialedit.gui.dragging import mouse_angle, snap_angle

if TYPE_CHECKING:
    from shapely.geometry.base import BaseGeometry

    from medialedit.core.deform.chain import ChainCut
    from medialedit.gui.model import ViewerModel

#: The total bend angle per degree the mouse turns about J (2: the grabbed end stays on the ray to the mouse).
BEND_GAIN = 2.0
#: The links a drag cuts when the panel leaves k automatic (``bend_links(90)``: turns of 5 degrees up to 90).
PREVIEW_LINKS = bend_links(90.0)
#: How far (px) beyond its inscribed radius a typed or clicked point may lie from the skeleton point it names.
POINT_SNAP = 4.0
PICK_FIRST = "pick the first joint of the reach (the shoulder) first"


@dataclass(frozen=True)
class ChainPreview:
    """A bend or a reach in progress.

    Parameters
    ----------
    cut : BendCut or ReachCut
        The core's cut (one per drag).
    figure : BaseGeometry
        The core's preview figure now.
    angles : tuple of float
        The turn at each joint of the chain now, in degrees.
    op : Bend or Reach or None
        What releasing applies (None while nothing turns).
    start : (float, float)
        The press (a bend's angle is measured from it), in pixels.
    second : (float, float)
        The point given to the core as a bend's E or a reach's J2 (on the skeleton), in pixels.
    click : (float, float)
        The click that names J (J1), from the selection at the start.
    snap : float
        The snap radius of that click (the selection's).
    angle : float
        A bend's total angle; a reach's turn at the first joint.
    links : int or None
        The k the panel asks for (None: automatic).
    released : bool
        The button is up: the preview stays until the document has applied it.
    """

    cut: BendCut | ReachCut
    figure: BaseGeometry
    angles: tuple[float, ...]
    op: Bend | Reach | None
    start: tuple[float, float]
    second: tuple[float, float]
    click: tuple[float, float]
    snap: float
    angle: float = 0.0
    links: int | None = None
    released: bool = False

    @property
    def kind(self) -> str:
        """``"bend"`` or ``"reach"``."""
        return "bend" if isinstance(self.cut, BendCut) else "reach"

    @property
    def chain(self) -> ChainCut:
        """The chain of joints being turned."""
        return self.cut.chain


def point_on_skeleton(skeleton: Skeleton, x: float, y: float, what: str = "point") -> SkeletonPoint:
    """The skeleton point nearest (x, y) (the core's ``nearest_point``), refused when (x, y) is far from it.

    Parameters
    ----------
    skeleton : Skeleton
        The full skeleton.
    x, y : float
        The press, click or typed point, in pixels.
    what : str
        How the message names the point.

    Returns
    -------
    SkeletonPoint
        The nearest point.

    Raises
    ------
    SkeletonError
        When (x, y) is more than :data:`POINT_SNAP` px beyond the point's inscribed circle.
    """
    p = skeleton.nearest_point(float(x), float(y))
    if not p.distance <= float(p.r) + POINT_SNAP:
        raise SkeletonError(f"no skeleton near the {what} ({x:.1f}, {y:.1f}): the nearest is {p.distance:.1f} px "
                            "away; press on the figure")
    return p


def release_links(cut: BendCut, angle: float, links: int | None) -> int:
    """The k a bend by ``angle`` is applied with: the panel's, else the drag's, raised to the core's default for
    the angle (no turn above 5 degrees) as far as links of at least 1 px allow."""
    if links is not None:
        return int(links)
    most = max(cut.k, int(cut.stretch.length))
    return max(cut.k, min(bend_links(angle), most))


class Chaining:
    """The bend or reach in progress (``preview``), and the stage of Reach mode."""

    def __init__(self, model: ViewerModel) -> None:
        self._model = model
        self.preview: ChainPreview | None = None
        #: Reach mode: the selection that names J1 once clicked (None: the stage is "first").
        self.first: Selection | None = None

    @property
    def stage(self) -> str:
        """Reach mode's stage: ``"first"``, ``"second"`` or ``"target"``."""
        if self.preview is not None and self.preview.kind == "reach":
            return "target"
        return "first" if self.first is None else "second"

    # ------------------------------------------------------------------- bend
    def begin_bend(self, x: float, y: float, links: int | None = None) -> ChainPreview:
        """Start bending from the selected joint to the skeleton point nearest the press at (x, y).

        Parameters
        ----------
        x, y : float
            The press, in pixels.
        links : int or None
            The panel's k (None: :data:`PREVIEW_LINKS` for the drag, see :func:`release_links`).

        Returns
        -------
        ChainPreview
            The preview at 0 degrees.

        Raises
        ------
        MedialEditError
            No selection, a press far from the skeleton, E not beyond J, a loop, a cut that fails.
        """
        doc = self._model.doc.require()
        sel = self._model.selection
        if sel is None:
            raise DeformationError("no joint selected: click near the skeleton first, then Alt+drag to bend")
        end = point_on_skeleton(doc.skeleton, x, y, "end point")
        k = PREVIEW_LINKS if links is None else int(links)
        try:
            cut = begin_bend(doc, sel.click[0], sel.click[1], end.x, end.y, k, sel.snap)
        except DeformationError:
            if links is not None or k == MIN_LINKS:
                raise
            cut = begin_bend(doc, sel.click[0], sel.click[1], end.x, end.y, MIN_LINKS, sel.snap)  # a short stretch
        angles = tuple(float(a) for a in cut.angles(0.0))
        press, second = (float(x), float(y)), (float(end.x), float(end.y))
        self._show(ChainPreview(cut, cut.figure_at(0.0), angles, None, press, second, sel.click, sel.snap, links=links))
        assert self.preview is not None
        return self.preview

    def bend_to(self, x: float, y: float, *, snap: bool = False) -> float:
        """Follow the mouse at (x, y): the total angle (see the module's description), snapped with ``snap``."""
        p = self.preview
        if p is None or p.released or not isinstance(p.cut, BendCut):
            return 0.0 if p is None else p.angle
        c = p.chain.centres[0]
        centre = (float(c[0]), float(c[1]))
        if math.hypot(x - centre[0], y - centre[1]) < 1e-9:
            return p.angle
        angle = BEND_GAIN * wrap_angle(mouse_angle(centre, (x, y)) - mouse_angle(centre, p.start))
        if snap:
            angle = snap_angle(angle)
        angle = max(-MAX_BEND, min(MAX_BEND, angle))
        if angle != p.angle:
            self.set_bend_angle(angle)
        return angle

    def set_bend_angle(self, angle: float) -> None:
        """Show the bend in progress turned by ``angle`` degrees in total."""
        p = self.preview
        assert p is not None and isinstance(p.cut, BendCut)
        cut = p.cut
        op = None
        if angle != 0.0:
            (x, y), (ex, ey) = p.click, p.second
            op = Bend(x, y, ex, ey, angle, k=release_links(cut, angle, p.links), snap=p.snap)
        angles = tuple(float(a) for a in cut.angles(angle))
        self._show(dataclasses.replace(p, angle=angle, angles=angles, figure=cut.figure_at(angle), op=op))

    # ------------------------------------------------------------------ reach
    def reach_click(self, x: float, y: float, tolerance: float) -> str:
        """A click in Reach mode at (x, y): the first joint, then the second (the cut is made then).

        Parameters
        ----------
        x, y : float
            The click, in pixels.
        tolerance : float
            How near (px) the skeleton a click outside the figure may be.

        Returns
        -------
        str
            The stage after the click.

        Raises
        ------
        MedialEditError
            A click far from the skeleton, J2 not beyond J1, a loop, a cut that fails (the stage stays).
        """
        doc = self._model.doc.require()
        if self.stage == "first":
            sel = self._model.picking.select(x, y)
            self.first = sel
            self._model.events.preview_changed.emit()
            return self.stage
        if self.stage == "second":
            assert self.first is not None
            elbow = point_on_skeleton(doc.skeleton, x, y, "second joint")
            sel = self.first
            cut = begin_reach(doc, sel.click[0], sel.click[1], elbow.x, elbow.y, sel.snap)
            self._show(ChainPreview(cut, cut.chain.figure_at((0.0, 0.0)), (0.0, 0.0), None, (float(x), float(y)),
                                    (elbow.x, elbow.y), sel.click, sel.snap))  # unturned until the mouse moves
        return self.stage

    def reach_to(self, tx: float, ty: float) -> None:
        """The limb's end follows the mouse at (tx, ty) (the core's two-link solution)."""
        p = self.preview
        if p is None or p.released or not isinstance(p.cut, ReachCut):
            return
        solution = p.cut.solve(float(tx), float(ty))
        (x1, y1), (x2, y2) = p.click, p.second
        op = Reach(x1, y1, x2, y2, float(tx), float(ty), snap=p.snap)
        self._show(dataclasses.replace(p, figure=p.cut.chain.figure_at(solution.angles), angles=solution.angles,
                                       angle=solution.angles[0], op=op))

    # ---------------------------------------------------------------- common
    def finish(self) -> Bend | Reach | None:
        """End the drag: the operation to apply (None when nothing turns); the preview stays, ``released``,
        until a document is shown."""
        p = self.preview
        if p is None or p.released:
            return None
        if p.op is None or max(abs(a) for a in p.angles) < 1e-9:
            self.cancel()
            return None
        self._show(dataclasses.replace(p, released=True))
        return p.op

    def cancel(self) -> None:
        """Escape: drop the preview (and Reach mode's first joint), change nothing."""
        if self.preview is not None or self.first is not None:
            self.first = None
            self._show(None)

    def forget(self) -> None:
        """A new document (or the same after a failure): nothing in progress."""
        self.preview = None
        self.first = None
        self._model.events.preview_changed.emit()

    def _show(self, preview: ChainPreview | None) -> None:
        self.preview = preview
        self._model.events.preview_changed.emit()


__all__ = ["BEND_GAIN", "POINT_SNAP", "PREVIEW_LINKS", "ChainPreview", "Chaining", "point_on_skeleton",
           "release_links"]
