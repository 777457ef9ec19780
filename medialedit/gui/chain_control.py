"""The chained edits of the editor window: a bend along a limb and a reach with two joints.

They come from the canvas (an Alt+drag's release, Reach mode's last click, see
:mod:`medialedit.gui.chain_input`) or from the panel's Bend / Reach section, and are applied as every edit is:
one job, one undo entry (:meth:`~medialedit.gui.edit_control.EditController.apply_operation`). The panel's
numbers are checked on the UI thread first by making the cut the job then reuses (the core keeps it on the
document), so a refusal (an end not beyond the joint, a loop) is a status-bar remark, not a message box. While
a bend or a reach is in progress the status bar says its angle or target and what the keys do.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from medialedit.core.deform import BendCut, ReachCut
from medialedit.core.edit import Bend, Reach, begin_bend, begin_reach
from medialedit.core.errors import DeformationError
from medialedit.gui.chain_input import message
from medialedit.gui.chaining import point_on_skeleton
from medialedit.gui.commands import chain_text
from medialedit.gui.picking import NO_SELECTION

if TYPE_CHECKING:
    from medialedit.gui.window import MainWindow

#: The status bar's messages during a bend or a reach start with these (and are cleared when it ends).
PREFIXES = ("Bending", "Reaching")
REMARK_MS = 6000


class ChainController:
    """Bends and reaches of the document shown in ``window``."""

    def __init__(self, window: MainWindow) -> None:
        self.window = window
        self.model = window.model
        chain_input = window.canvas.chain_input
        box = window.panel.chain_box
        chain_input.requested.connect(self.apply)
        chain_input.notice.connect(lambda text: window.notice(text, REMARK_MS))
        chain_input.links = box.links_value
        box.bend_requested.connect(self.apply_bend_numbers)
        box.reach_requested.connect(self.apply_reach_numbers)
        window.signals.preview_changed.connect(self._on_preview)

    def apply(self, op: Bend | Reach) -> None:
        """Apply a bend or a reach as one undo entry; after a bend the joint stays selected."""
        sel = self.model.selection
        keep = None
        if isinstance(op, Bend) and sel is not None:
            first = op.angle / (2.0 * op.links)  # the turn at J itself (A / 2k)
            keep = lambda: self.model.picking.keep_after(sel, first)  # noqa: E731
        what = "Bend" if isinstance(op, Bend) else "Reach"
        self.window.edits.apply_operation(op, chain_text(op, None if sel is None else sel.centre), what, keep=keep)

    def apply_bend_numbers(self, ex: float, ey: float, angle: float, links: int | None) -> None:
        """The panel's Apply bend: from the selected joint to the skeleton point nearest (ex, ey)."""
        doc, sel = self.model.document, self.model.selection
        if doc is None or sel is None or self.window.busy:
            self.window.notice(f"Cannot bend: {NO_SELECTION}", REMARK_MS)
            return
        try:
            end = point_on_skeleton(doc.skeleton, ex, ey, "end point")
            op = Bend(sel.click[0], sel.click[1], end.x, end.y, float(angle), k=links, snap=sel.snap)
            if op.angle == 0.0:
                raise DeformationError("a bend by 0 degrees changes nothing: give an angle")
            begin_bend(doc, op.x, op.y, op.ex, op.ey, op.links, op.snap)  # the cut the job reuses
        except Exception as err:  # noqa: BLE001 - a remark, never a crash
            self.window.notice(f"Cannot bend: {message(err)}", REMARK_MS)
            return
        self.apply(op)

    def apply_reach_numbers(self, x2: float, y2: float, tx: float, ty: float) -> None:
        """The panel's Apply reach: the selected joint and the one nearest (x2, y2) reach for (tx, ty)."""
        doc, sel = self.model.document, self.model.selection
        if doc is None or sel is None or self.window.busy:
            self.window.notice(f"Cannot reach: {NO_SELECTION}", REMARK_MS)
            return
        try:
            elbow = point_on_skeleton(doc.skeleton, x2, y2, "second joint")
            op = Reach(sel.click[0], sel.click[1], elbow.x, elbow.y, float(tx), float(ty), snap=sel.snap)
            begin_reach(doc, op.x1, op.y1, op.x2, op.y2, op.snap).solve(op.tx, op.ty)  # the cut the job reuses
        except Exception as err:  # noqa: BLE001 - a remark, never a crash
            self.window.notice(f"Cannot reach: {message(err)}", REMARK_MS)
            return
        self.apply(op)

    def status(self) -> str:
        """The status bar's text for the bend or reach in progress ('' when none is)."""
        p = self.model.chain.preview
        if p is None or p.released:
            return ""
        jx, jy = p.click
        if isinstance(p.cut, BendCut):
            k = p.cut.k if p.op is None else p.op.links
            ex, ey = p.second
            return (f"Bending {p.angle:.1f} deg over {k} links from ({jx:.0f}, {jy:.0f}) to ({ex:.0f}, {ey:.0f}): "
                    "release to apply, Shift snaps to 15 deg, Escape cancels")
        assert isinstance(p.cut, ReachCut)
        if p.op is None:
            return "Reaching: move the mouse to place the limb's end, click to apply, Escape starts again"
        solution = p.cut.solve(p.op.tx, p.op.ty)
        a1, a2 = solution.angles
        far = "" if solution.reachable else " (out of reach: the limb stretches towards it)"
        return (f"Reaching for ({p.op.tx:.0f}, {p.op.ty:.0f}){far}: turns {a1:.1f} and {a2:.1f} deg; click to "
                "apply, Escape starts again")

    def _on_preview(self) -> None:
        bar = self.window.statusBar()
        text = self.status()
        if text:
            bar.showMessage(text)
        elif bar.currentMessage().startswith(PREFIXES):
            bar.clearMessage()
        self.window.show_hint()  # Reach mode's stage may have changed


__all__ = ["ChainController"]
