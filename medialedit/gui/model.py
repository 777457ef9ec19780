"""The viewer model of the editor: everything the window shows and the user is doing, without any widget.

It holds the :class:`~medialedit.core.edit.document.EditDocument`, the layer switches, the pruning threshold and the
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

from medialedit.core.deform import Cut, resolve_joint, snap_joint
from medialedit.core.edit.document import EditDocument, Rotation
from medialedit.core.errors import DeformationError, MedialEditError
from medialedit.core.medial.prune import prune
from medialedit.core.medial.skeleton import Side, SkeletonPoint
from medialedit.core.shape.figure import figure_covers, figure_rings
from medialedit.gui.selection import Selection, far_node, same_point, same_side, selection_towards
from medialedit.gui.selection import side_index as _side_index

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
MAX_CUTS = 32  # cuts kept per selection (one per resolved joint and side)


class Mode(Enum):
    """What a click on the canvas does."""

    ROTATE = "rotate"
    DRAW = "draw"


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
        self._preferred_sides: dict[tuple, Side] = {}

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
        self._preferred_sides.clear()  # which sides pruning shows decides the side first offered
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
        must be for a click to pick a joint. The joint shown is the one a click there would select (the core's
        ``resolve_joint``), the fragment the one a press there would turn (the core's cut)."""
        if self.document is None or self.busy or self.mode is not Mode.ROTATE or self.preview is not None:
            return self.hover
        skeleton = self.document.skeleton
        nearest = skeleton.nearest_point(x, y)
        inside = bool(figure_covers(self.document.figure, x, y))
        joint_point = None
        if nearest.distance <= tolerance or (inside and self.selection is None):
            joint_point = self._pick_point(x, y)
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
        inside = figure_covers(self.document.figure, x, y)
        if skeleton.nearest_point(x, y).distance <= tolerance or (inside and self.selection is None):
            self.select(x, y)
        elif self.selection is not None and inside:
            _side, target = self.side_at(x, y)
            self._select_towards(target)
        else:
            self.clear_selection()
        return self.selection

    def select(self, x: float, y: float) -> Selection:
        """Select the joint that a rotation at (x, y) turns about: the core's ``resolve_joint``, as the document
        uses when applying it (near an earlier joint's disk that is not always the vertex ``snap_joint`` names).

        The side first chosen is the one leading to the smallest fragment (fewest skeleton edges) among the sides
        that pruning shows, usually the limb's tip. Raises :class:`~medialedit.core.errors.SkeletonError` when
        (x, y) is far from the skeleton.
        """
        self._require_document()
        self._cuts.clear()
        self.selection = self._pick(x, y)
        self.selection_changed.emit()
        return self.selection

    def _pick(self, x: float, y: float) -> Selection:
        """The selection a click at (x, y) makes (see :meth:`select`), without changing anything."""
        skeleton = self._require_document().skeleton
        first = snap_joint(skeleton, x, y)
        sides = tuple(skeleton.sides(first))
        if not sides:
            raise DeformationError("nothing to turn at this point of the skeleton")
        click = (float(x), float(y))
        sel = selection_towards(skeleton, click, far_node(skeleton, sides[self._preferred(first, sides)]))
        best = self._preferred(sel.joint_point, sel.sides)
        if best != sel.side_index:
            # the resolved joint is another point: offer its smallest side if the core keeps that joint for it
            other = selection_towards(skeleton, click, sel.targets[best])
            if same_point(other.joint_point, sel.joint_point) and other.side_index == best:
                sel = other
        return sel

    def _pick_point(self, x: float, y: float) -> SkeletonPoint | None:
        try:
            return self._pick(x, y).joint_point
        except MedialEditError:
            return None

    def _preferred(self, point: SkeletonPoint, sides: tuple[Side, ...]) -> int:
        """The side leading to the smallest fragment among those pruning shows (the limb's tip, not a spur);
        cached per vertex or edge (the walks from inside an edge do not depend on where in it)."""
        key = ("node", point.node) if point.node is not None else ("edge", point.edge)
        if key not in self._preferred_sides:
            skeleton = self._require_document().skeleton
            sizes = [len(skeleton.walk(point, s).edges) + (0 if self._is_shown(s) else 10**9) for s in sides]
            self._preferred_sides[key] = sides[int(np.argmin(sizes))]
        return _side_index(sides, self._preferred_sides[key])

    def set_side(self, index: int) -> None:
        """Make side ``index`` of the selected joint the one to turn (the joint shown follows the core: should
        it resolve that side's rotation at another point, the selection moves there)."""
        if self.selection is None or not 0 <= index < len(self.selection.sides):
            return
        if index != self.selection.side_index:
            self._select_towards(self.selection.targets[index])

    def _select_towards(self, target: tuple[float, float]) -> None:
        """Select the joint and side that a rotation at the click towards ``target`` turns (the core decides)."""
        sel = self.selection
        assert sel is not None
        new = selection_towards(self._require_document().skeleton, sel.click, target)
        if not (same_point(new.joint_point, sel.joint_point) and same_side(new.side, sel.side)):
            self.selection = new
            self.selection_changed.emit()

    def clear_selection(self) -> None:
        if self.selection is not None:
            self.selection = None
            self._cuts.clear()
            self.selection_changed.emit()

    def side_target(self, side: Side) -> tuple[float, float]:
        """A point of ``side``'s fragment (its far node), which the core's ``choose_side`` maps back to it."""
        return far_node(self._require_document().skeleton, side)

    def rotation_for_selection(self, angle: float) -> Rotation:
        """The :class:`Rotation` of the selected joint and side by ``angle`` degrees (at the click, towards the
        side's target: the core resolves it to the joint shown)."""
        if self.selection is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        sel = self.selection
        tx, ty = sel.target if sel.target is not None else self.side_target(sel.side)
        x, y = sel.click
        return Rotation(x=x, y=y, tx=tx, ty=ty, angle=float(angle))

    def side_at(self, x: float, y: float) -> tuple[Side, tuple[float, float]]:
        """The side that pressing at (x, y) turns about the selected click, and the (tx, ty) to give the core.

        The core's ``resolve_joint`` at the click towards (x, y) decides. When it names a side that pruning
        hides (a spur towards a corner of the outline, a sliver to turn), the shown side of the selected joint
        whose moving part (made by the core) holds (x, y) is taken instead, else the selected side: the user
        sees and drags the pruned skeleton.
        """
        document = self._require_document()
        sel = self.selection
        if sel is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        joint = resolve_joint(document.skeleton, *sel.click, x, y)
        shown = [i for i, s in enumerate(sel.sides) if self._is_shown(s)]
        if self._is_shown(joint.side) or not shown:
            return joint.side, (float(x), float(y))
        for i in shown:
            cut = self._cut_for(sel.targets[i])
            if cut is not None and figure_covers(cut.moving, x, y):
                return cut.joint.side, sel.targets[i]
        i = sel.side_index if sel.side_index in shown else shown[0]
        return sel.sides[i], sel.targets[i]

    def _is_shown(self, side: Side) -> bool:
        shown = self.shown_edges
        n_edges = len(self._require_document().skeleton.edge_nodes)
        return len(shown) != n_edges or bool(shown[int(side.edge)])

    def _cut_for(self, target: tuple[float, float]) -> Cut | None:
        """The core's cut for a rotation at the selected click towards ``target`` (``None`` when refused);
        cached per resolved joint and side, which is all the cut depends on."""
        assert self.selection is not None and self.document is not None
        cx, cy = self.selection.click
        try:
            joint = resolve_joint(self.document.skeleton, cx, cy, *target)
        except MedialEditError:
            return None
        p, s = joint.point, joint.side
        key = (p.x, p.y, p.node, p.edge, int(s.edge), int(s.towards), bool(s.forward))
        if key not in self._cuts:
            if len(self._cuts) > MAX_CUTS:
                self._cuts.clear()
            try:
                self._cuts[key] = self.document.begin_preview(cx, cy, *target)
            except MedialEditError:
                self._cuts[key] = None
        return self._cuts[key]

    def _cut_towards(self, x: float, y: float) -> Cut | None:
        """The fragment that pressing at (x, y) would turn around the selected joint."""
        _side, target = self.side_at(x, y)
        return self._cut_for(target)

    # --------------------------------------------------------------------- drag
    def begin_drag(self, x: float, y: float) -> Preview:
        """Start turning, about the selected click, the fragment that holds (x, y).

        The selection becomes the joint and side of the core's cut (they differ from the selected ones only
        when the press is in another side's fragment, or the core resolves that side at another point).
        Raises :class:`MedialEditError` (no selection, joint on a loop); nothing changes then.
        """
        document = self._require_document()
        if self.selection is None:
            raise DeformationError("no joint selected: click near the skeleton first")
        cx, cy = self.selection.click
        _side, target = self.side_at(x, y)
        cut = document.begin_preview(cx, cy, *target)
        sel = self.selection
        if not (same_point(cut.joint.point, sel.joint_point) and same_side(cut.joint.side, sel.side)):
            self.selection = selection_towards(document.skeleton, sel.click, target)
            self.selection_changed.emit()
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
