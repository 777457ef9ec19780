"""The viewer model of the editor: everything the window shows and the user is doing, without any widget.

It holds the :class:`~medialedit.core.document.EditDocument`, the layer switches, the pruning threshold and the
edges it keeps, the selected joint and side, the hover state, the polygon being drawn and the live preview of a
drag. Views listen to its Qt signals (QtCore only) and draw it; it is tested without a window.

All coordinates are image coordinates: x = column, y = row, pixel centres at integers. Angles are degrees,
counter-clockwise on screen. Every geometric question (nearest joint, sides, fragments, cuts, the rotated
figure) is asked of :mod:`medialedit.core`; the model only turns mouse positions into angles (atan2) and snaps
them to 15 degrees.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from enum import Enum

import numpy as np
from PySide6.QtCore import QObject, Signal

from medialedit.core.deform import Cut, choose_side, snap_joint
from medialedit.core.document import EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.figure import figure_rings
from medialedit.core.prune import prune
from medialedit.core.skeleton import Side, SkeletonPoint

LAYERS: tuple[str, ...] = ("image", "outline", "pruned", "full", "circles")
LAYER_TITLES: dict[str, str] = {
    "image": "Image",
    "outline": "Figure outline",
    "pruned": "Pruned skeleton",
    "full": "Full skeleton (pruned branches marked)",
    "circles": "Inscribed circles",
}
SNAP_DEGREES = 15.0
DEFAULT_EPS = 1.5


class Mode(Enum):
    """What a click on the canvas does."""

    ROTATE = "rotate"
    DRAW = "draw"


@dataclass(frozen=True)
class Selection:
    """The selected joint: where the user clicked (image coordinates), the joint the core snapped it to, its sides
    and which of them is the one to turn."""

    click: tuple[float, float]
    joint_point: SkeletonPoint
    sides: tuple[Side, ...]
    side_index: int

    @property
    def side(self) -> Side:
        return self.sides[self.side_index]


@dataclass(frozen=True)
class Hover:
    """What lies under the cursor: the joint a click would pick (``None`` when far from the skeleton), the
    fragment a drag would turn (``None`` without a selection), and the radius of the nearest inscribed circle."""

    x: float
    y: float
    joint_point: SkeletonPoint | None
    cut: Cut | None
    radius: float | None


@dataclass(frozen=True)
class Preview:
    """A drag in progress: the cut, where it started, the current angle and the figure the core gives for it."""

    cut: Cut
    start: tuple[float, float]
    angle: float
    figure: object
    target: tuple[float, float] | None = None  # the (tx, ty) given to the core (default: ``start``)
    released: bool = False  # the button is up: shown until the document has applied it


def mouse_angle(centre: tuple[float, float], point: tuple[float, float]) -> float:
    """The direction from ``centre`` to ``point`` in degrees, counter-clockwise on screen (y grows down)."""
    return math.degrees(math.atan2(-(point[1] - centre[1]), point[0] - centre[0]))


def wrap_angle(angle: float) -> float:
    """``angle`` brought into (-180, 180]."""
    a = math.fmod(angle, 360.0)
    if a <= -180.0:
        a += 360.0
    elif a > 180.0:
        a -= 360.0
    return a


def snap_angle(angle: float, step: float = SNAP_DEGREES) -> float:
    """``angle`` rounded to a multiple of ``step`` degrees."""
    return float(step * round(angle / step))


class ViewerModel(QObject):
    """State of the editor window, with a signal for each part that views draw."""

    document_changed = Signal()
    image_changed = Signal()
    prune_changed = Signal()
    layers_changed = Signal()
    hover_changed = Signal()
    selection_changed = Signal()
    preview_changed = Signal()
    draw_changed = Signal()
    mode_changed = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document: EditDocument | None = None
        self.image_rgba: np.ndarray | None = None
        self.layers: dict[str, bool] = {name: name in ("image", "outline", "pruned") for name in LAYERS}
        self.prune_eps: float = DEFAULT_EPS
        self.shown_edges: np.ndarray = np.zeros(0, dtype=bool)
        self.selection: Selection | None = None
        self.hover: Hover | None = None
        self.preview: Preview | None = None
        self.mode: Mode = Mode.ROTATE
        self.draw_points: list[tuple[float, float]] = []
        self.draw_cursor: tuple[float, float] | None = None
        self.rebuild_ms: float | None = None
        self.busy: bool = False
        self._cuts: dict[tuple, Cut | None] = {}

    # ----------------------------------------------------------------- document
    def set_document(self, document: EditDocument | None, *, rebuild_ms: float | None = None) -> None:
        """Show ``document`` (a new one, or the same one after a change); clears selection, hover and preview."""
        self.document = document
        if rebuild_ms is not None:
            self.rebuild_ms = rebuild_ms
        self._forget_interaction()
        self._update_prune()
        self.document_changed.emit()

    def set_image(self, rgba: np.ndarray | None) -> None:
        """The picture shown under the figure: the core's render of the document, (H, W, 4) uint8."""
        self.image_rgba = rgba
        self.image_changed.emit()

    def apply(self, rotation: Rotation) -> None:
        """Apply ``rotation`` to the document through the core and show the result.

        Raises the core's :class:`MedialEditError` on refusal; the document is then as it was.
        """
        document = self._require_document()
        t0 = time.perf_counter()
        document.apply(rotation)
        self.set_document(document, rebuild_ms=(time.perf_counter() - t0) * 1000.0)

    def undo(self) -> None:
        """Undo the document's last rotation."""
        document = self._require_document()
        document.undo()
        self.set_document(document)

    def redo(self) -> None:
        """Redo the document's last undone rotation."""
        document = self._require_document()
        document.redo()
        self.set_document(document)

    def figure_info(self) -> dict[str, object]:
        """Counts about the figure: components, holes, outline vertices (of its polygon), skeleton vertices and
        edges, and the edges that pruning shows."""
        if self.document is None:
            return {}
        figure = self.document.figure
        polygons = list(getattr(figure, "geoms", [figure]))
        skeleton = self.document.skeleton
        return {
            "components": len(polygons),
            "holes": sum(len(p.interiors) for p in polygons),
            "outline vertices": int(sum(len(ring) for ring in figure_rings(figure))),
            "vertices": int(len(skeleton.nodes)),
            "edges": int(len(skeleton.edge_nodes)),
            "shown edges": int(self.shown_edges.sum()),
        }

    # ------------------------------------------------------------------ layers
    def set_layer(self, name: str, visible: bool) -> None:
        """Show or hide one of :data:`LAYERS`."""
        if name not in self.layers:
            raise KeyError(name)
        if self.layers[name] != visible:
            self.layers[name] = visible
            self.layers_changed.emit()

    def set_prune_eps(self, eps: float) -> None:
        """Change the pruning threshold (pixels); the shown skeleton follows at once."""
        eps = max(0.0, float(eps))
        if eps != self.prune_eps:
            self.prune_eps = eps
            self._update_prune()

    def _update_prune(self) -> None:
        if self.document is None:
            self.shown_edges = np.zeros(0, dtype=bool)
        else:
            self.shown_edges = np.asarray(prune(self.document.skeleton, self.prune_eps), dtype=bool)
        self.prune_changed.emit()

    # -------------------------------------------------------------------- mode
    def set_mode(self, mode: Mode) -> None:
        """Switch between rotating and drawing; drops a half-drawn polygon and any drag."""
        if mode is self.mode:
            return
        self.cancel_drag()
        self.draw_discard()
        self.mode = mode
        self.hover = None
        self.hover_changed.emit()
        self.mode_changed.emit()

    # ------------------------------------------------------- hover, selection
    def hover_at(self, x: float, y: float, tolerance: float) -> Hover | None:
        """Update the hover state for the cursor at (x, y); ``tolerance`` is how near (image pixels) the skeleton
        must be for a click to pick a joint."""
        if self.document is None or self.busy or self.mode is not Mode.ROTATE or self.preview is not None:
            return self.hover
        skeleton = self.document.skeleton
        nearest = skeleton.nearest_point(x, y)
        inside = bool(self.document.figure.covers(_point(x, y)))
        joint_point = None
        if nearest.distance <= tolerance or (inside and self.selection is None):
            joint_point = self._snap(x, y)
        cut = self._cut_towards(x, y) if self.selection is not None else None
        radius = float(nearest.r) if inside else None
        self.hover = Hover(x, y, joint_point, cut, radius)
        self.hover_changed.emit()
        return self.hover

    def clear_hover(self) -> None:
        """The cursor left the canvas."""
        if self.hover is not None:
            self.hover = None
            self.hover_changed.emit()

    def click_at(self, x: float, y: float, tolerance: float) -> Selection | None:
        """A click in rotate mode: pick the joint near (x, y), or pick the side of the selected joint whose
        fragment holds (x, y), or clear the selection when nothing is there."""
        if self.document is None or self.busy:
            return self.selection
        skeleton = self.document.skeleton
        inside = self.document.figure.covers(_point(x, y))
        if skeleton.nearest_point(x, y).distance <= tolerance or (inside and self.selection is None):
            self.select(x, y)
        elif self.selection is not None and inside:
            side, _target = self.side_at(x, y)
            self.set_side(_side_index(self.selection.sides, side))
        else:
            self.clear_selection()
        return self.selection

    def select(self, x: float, y: float) -> Selection:
        """Select the joint the core snaps (x, y) to, as the document will when applying a rotation there.

        The side first chosen is the one leading to the smallest fragment (fewest skeleton edges) among the sides
        that pruning shows, usually the limb's tip. Raises :class:`~medialedit.core.errors.SkeletonError` when
        (x, y) is far from the skeleton.
        """
        document = self._require_document()
        skeleton = document.skeleton
        joint_point = snap_joint(skeleton, x, y)
        sides = tuple(skeleton.sides(joint_point))
        if not sides:
            raise DeformationError("nothing to turn at this point of the skeleton")
        # the first side offered: the smallest fragment among those pruning shows (the limb's tip, not a spur)
        self._cuts.clear()
        sizes = [len(skeleton.walk(joint_point, s).edges) + (0 if self._is_shown(s) else 10**9) for s in sides]
        self.selection = Selection((float(x), float(y)), joint_point, sides, int(np.argmin(sizes)))
        self.selection_changed.emit()
        return self.selection

    def set_side(self, index: int) -> None:
        """Make side ``index`` of the selected joint the one to turn."""
        if self.selection is None or not 0 <= index < len(self.selection.sides):
            return
        if index != self.selection.side_index:
            s = self.selection
            self.selection = Selection(s.click, s.joint_point, s.sides, index)
            self.selection_changed.emit()

    def clear_selection(self) -> None:
        if self.selection is not None:
            self.selection = None
            self._cuts.clear()
            self.selection_changed.emit()

    def side_target(self, side: Side) -> tuple[float, float]:
        """A point that the core's ``choose_side`` maps back to ``side``: the far node of the side's edge, which
        lies in that side's fragment."""
        document = self._require_document()
        x, y = document.skeleton.nodes[int(side.towards)]
        return float(x), float(y)

    def rotation_for_selection(self, angle: float) -> Rotation:
        """The :class:`Rotation` of the selected joint and side by ``angle`` degrees."""
        if self.selection is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        tx, ty = self.side_target(self.selection.side)
        x, y = self.selection.click
        return Rotation(x=x, y=y, tx=tx, ty=ty, angle=float(angle))

    def _snap(self, x: float, y: float) -> SkeletonPoint | None:
        try:
            return snap_joint(self._require_document().skeleton, x, y)
        except MedialEditError:
            return None

    def side_at(self, x: float, y: float) -> tuple[Side, tuple[float, float]]:
        """The side of the selected joint that pressing at (x, y) turns, and the (tx, ty) to give the core for it.

        The core's ``choose_side`` decides. When it names a side that pruning hides (a spur towards a corner of
        the outline, a sliver to turn), the shown side whose moving part (made by the core) holds (x, y) is
        taken instead, else the selected side: the user sees and drags the pruned skeleton.
        """
        document = self._require_document()
        sel = self.selection
        if sel is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        side = choose_side(document.skeleton, sel.joint_point, x, y)
        shown = [s for s in sel.sides if self._is_shown(s)]
        if self._is_shown(side) or not shown:
            return side, (float(x), float(y))
        here = _point(x, y)
        for s in shown:
            cut = self._cut_of(s)
            if cut is not None and cut.moving.covers(here):
                return s, self.side_target(s)
        fallback = sel.side if self._is_shown(sel.side) else shown[0]
        return fallback, self.side_target(fallback)

    def _is_shown(self, side: Side) -> bool:
        shown = self.shown_edges
        n_edges = len(self._require_document().skeleton.edge_nodes)
        return len(shown) != n_edges or bool(shown[int(side.edge)])

    def _cut_of(self, side: Side, target: tuple[float, float] | None = None) -> Cut | None:
        """The core's cut of the selected joint on ``side`` (cached per side; ``None`` when refused)."""
        key = (int(side.edge), int(side.towards))
        if key not in self._cuts:
            assert self.selection is not None and self.document is not None
            cx, cy = self.selection.click
            tx, ty = target if target is not None else self.side_target(side)
            try:
                self._cuts[key] = self.document.begin_preview(cx, cy, tx, ty)
            except MedialEditError:
                self._cuts[key] = None
        return self._cuts[key]

    def _cut_towards(self, x: float, y: float) -> Cut | None:
        """The fragment that pressing at (x, y) would turn around the selected joint."""
        side, target = self.side_at(x, y)
        return self._cut_of(side, target)

    # --------------------------------------------------------------------- drag
    def begin_drag(self, x: float, y: float) -> Preview:
        """Start turning, around the selected joint, the fragment that holds (x, y).

        Raises :class:`MedialEditError` (no selection, joint on a loop); nothing changes then.
        """
        document = self._require_document()
        if self.selection is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        cx, cy = self.selection.click
        _side, target = self.side_at(x, y)
        cut = document.begin_preview(cx, cy, *target)
        self.preview = Preview(cut, (float(x), float(y)), 0.0, cut.figure_at(0.0), target)
        self.preview_changed.emit()
        return self.preview

    def drag_to(self, x: float, y: float, *, snap: bool = False) -> float:
        """Follow the mouse at (x, y): the angle turned since the press, snapped to 15 degrees with ``snap``."""
        if self.preview is None or self.preview.released:
            return 0.0 if self.preview is None else self.preview.angle
        p = self.preview
        centre = (float(p.cut.centre[0]), float(p.cut.centre[1]))
        if math.hypot(x - centre[0], y - centre[1]) < 1e-9:
            return p.angle
        angle = wrap_angle(mouse_angle(centre, (x, y)) - mouse_angle(centre, p.start))
        if snap:
            angle = wrap_angle(snap_angle(angle))
        if angle != p.angle:
            self.preview = Preview(p.cut, p.start, angle, p.cut.figure_at(angle), p.target)
            self.preview_changed.emit()
        return angle

    def finish_drag(self) -> Rotation | None:
        """End the drag: the :class:`Rotation` to apply (``None`` for no drag or a zero angle).

        The preview stays, marked ``released``, until :meth:`set_document` shows the result (or a failure)."""
        if self.preview is None or self.preview.released:
            return None
        p = self.preview
        if p.angle == 0.0:
            self.preview = None
            self.preview_changed.emit()
            return None
        # the preview stays on screen, frozen, until the new document is shown (no flash of the old pose)
        self.preview = Preview(p.cut, p.start, p.angle, p.figure, p.target, released=True)
        self.preview_changed.emit()
        x, y = self.selection.click if self.selection is not None else p.cut.centre
        tx, ty = p.target if p.target is not None else p.start
        return Rotation(x=float(x), y=float(y), tx=tx, ty=ty, angle=p.angle)

    def cancel_drag(self) -> None:
        """Escape during a drag: drop the preview, change nothing."""
        if self.preview is not None:
            self.preview = None
            self.preview_changed.emit()

    # --------------------------------------------------------------------- draw
    def draw_add(self, x: float, y: float) -> None:
        """Add a vertex (image coordinates) to the polygon being drawn."""
        self.draw_points.append((float(x), float(y)))
        self.draw_changed.emit()

    def draw_pop(self) -> None:
        """Remove the last vertex of the polygon being drawn."""
        if self.draw_points:
            self.draw_points.pop()
            self.draw_changed.emit()

    def draw_move(self, x: float, y: float) -> None:
        """The cursor while drawing (for the rubber band to the next vertex)."""
        self.draw_cursor = (float(x), float(y))
        self.draw_changed.emit()

    def draw_discard(self) -> None:
        """Forget the polygon being drawn."""
        if self.draw_points or self.draw_cursor is not None:
            self.draw_points = []
            self.draw_cursor = None
            self.draw_changed.emit()

    def draw_take(self) -> np.ndarray:
        """Close the polygon: its vertices (N, 2) in image coordinates; the drawing starts afresh."""
        points = np.array(self.draw_points, dtype=float).reshape(-1, 2)
        self.draw_points = []
        self.draw_cursor = None
        self.draw_changed.emit()
        return points

    def draw_size(self) -> tuple[int, int] | None:
        """The canvas size to give a drawn figure: the current document's, or ``None`` (the core decides)."""
        if self.document is None:
            return None
        w, h = self.document.size
        return int(w), int(h)

    # ------------------------------------------------------------------ helpers
    def _require_document(self) -> EditDocument:
        if self.document is None:
            raise DeformationError("no document: open an image or draw a polygon first")
        return self.document

    def _forget_interaction(self) -> None:
        self.selection = None
        self.hover = None
        self.preview = None
        self._cuts.clear()
        self.selection_changed.emit()
        self.hover_changed.emit()
        self.preview_changed.emit()


def _side_index(sides: tuple[Side, ...], side: Side) -> int:
    for i, s in enumerate(sides):
        if s.edge == side.edge and s.towards == side.towards:
            return i
    return 0


def _point(x: float, y: float):
    from shapely.geometry import Point

    return Point(x, y)


__all__ = [
    "LAYERS",
    "LAYER_TITLES",
    "Hover",
    "Mode",
    "Preview",
    "Selection",
    "ViewerModel",
    "mouse_angle",
    "snap_angle",
    "wrap_angle",
]
