"""The edit document: a figure (from an image or drawn by hand), its skeleton, and the rotations applied.

Every state's figure is kept, so undo and redo restore exactly the earlier figures; skeletons not among the last
few used are built again on demand, the same arrays (:mod:`medialedit.core.edit.history`). Sessions are JSON
files holding what is needed to replay the edits: the source image's path and SHA-256 checksum (or the drawn
polygon), the mask options and the operations (:mod:`medialedit.core.edit.session`).

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.errors import GEOSException

from medialedit.core.deform import Cut, check_angle, cut_fragment, resolve_joint
from medialedit.core.edit import session as _session
from medialedit.core.edit.canvas import CANVAS_MARGIN, MIN_CANVAS, drawn_canvas
from medialedit.core.edit.history import Rotation, SkeletonCell, SkeletonKeeper, Step, rotation_step, undoing_step
from medialedit.core.edit.operations import Bend, Reach
from medialedit.core.edit.session import SESSION_FORMAT, SESSION_VERSION
from medialedit.core.errors import DeformationError
from medialedit.core.medial import Skeleton, build_skeleton
from medialedit.core.shape import Figure, figure_from_points, wrap_angle

if TYPE_CHECKING:
    from medialedit.core.raster import MaskOptions, SourceImage



class EditDocument:
    """A figure with its full skeleton and its history of rotations.

    Usually made by :meth:`from_image`, :meth:`from_polygon` or :meth:`load_session`. :attr:`figure`,
    :attr:`skeleton` and :attr:`operations` follow undo and redo; the other attributes are fixed.

    Parameters
    ----------
    figure : Figure
        The initial figure.
    skeleton : Skeleton
        Its full skeleton.
    size : (int, int)
        The canvas (width, height) in pixels.
    source : SourceImage or None, default None
        The image the figure was traced from.
    mask_options : MaskOptions or None, default None
        The options the mask was made with.
    mask : ndarray (H, W) bool or None, default None
        The source's figure mask.
    drawn : ndarray (N, 2) or None, default None
        The hand-drawn polygon, for a document without an image.
    dropped_pixels, filled_pixels : int, default 0
        The mask pixels the traced figure leaves out or adds (see
        :class:`~medialedit.core.raster.boundary.Boundary`).
    """

    def __init__(
        self,
        figure: Figure,
        skeleton: Skeleton,
        *,
        size: tuple[int, int],
        source: SourceImage | None = None,
        mask_options: MaskOptions | None = None,
        mask: np.ndarray | None = None,
        drawn: np.ndarray | None = None,
        dropped_pixels: int = 0,
        filled_pixels: int = 0,
    ) -> None:
        self.source = source
        self.mask_options = mask_options
        self.mask = mask
        self.drawn = drawn
        self.size = (int(size[0]), int(size[1]))
        self.dropped_pixels = int(dropped_pixels)
        self.filled_pixels = int(filled_pixels)
        self._initial = SkeletonCell(figure, skeleton, strong=True)
        self._keeper = SkeletonKeeper()  # shared with the snapshots; the steps hold their skeletons weakly
        self._steps: list[Step] = []
        self._applied = 0
        # the last cut made, for the skeleton it was made on (a drag's release applies the same cut)
        self._preview: tuple[Skeleton, tuple[float, ...], Cut] | None = None
        #: caches of derived pictures (background fill, ...), owned by medialedit.core.output.render
        self.render_cache: dict[str, Any] = {}
        #: the ObjectReport of the mask (specks left out, object picked; medialedit.core.raster.objects) or None
        self.objects: Any = None

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_image(
        cls, path: str | os.PathLike, mask_options: MaskOptions | None = None, *, max_pixels: int | None = None,
        progress: Callable[[float], None] | None = None,
    ) -> EditDocument:
        """Read the image at ``path``, mask it, trace its boundary and build the skeleton.

        Parameters
        ----------
        path : str or os.PathLike
            The image file.
        mask_options : MaskOptions or None, default None
            How to mask it; None: the defaults.
        max_pixels : int or None, default None
            Overrides :func:`~medialedit.core.raster.image.read_image`'s pixel limit when given.
        progress : callable or None, default None
            Called with the fraction done (0 to 1) after each stage; an exception it raises (a cancellation)
            stops the work there.

        Returns
        -------
        EditDocument
            A document with no rotations yet.

        Raises
        ------
        ImageError, FigureError, SkeletonError
            From the reading, tracing and skeleton stages.
        """
        from medialedit.core.raster import MaskOptions, read_image, trace_boundary

        report = progress if progress is not None else (lambda _fraction: None)
        options = mask_options if mask_options is not None else MaskOptions()
        source = read_image(str(path)) if max_pixels is None else read_image(str(path), max_pixels=max_pixels)
        report(0.3)
        mask, objects = options.apply_report(source)
        report(0.4)
        boundary = trace_boundary(mask)
        report(0.55)
        skeleton = build_skeleton(boundary.figure)
        report(1.0)
        doc = cls(
            boundary.figure,
            skeleton,
            size=(source.width, source.height),
            source=source,
            mask_options=options,
            mask=mask,
            dropped_pixels=boundary.dropped_pixels,
            filled_pixels=int(getattr(boundary, "filled_pixels", 0)),
        )
        if objects.components is None:
            objects = dataclasses.replace(objects, components=int(boundary.components))
        doc.objects = objects
        return doc

    @classmethod
    def from_polygon(
        cls, points: np.ndarray | list, size: tuple[int, int] | None = None, *, max_pixels: int | None = None
    ) -> EditDocument:
        """A document on a hand-drawn polygon, without an image.

        Parameters
        ----------
        points : array_like (N, 2)
            The polygon's vertices in canvas coordinates.
        size : (int, int) or None, default None
            The blank canvas (width, height); None: the polygon's extent plus :data:`CANVAS_MARGIN`, at least
            :data:`MIN_CANVAS` px a side.
        max_pixels : int or None, default None
            The limit on the canvas's width x height; None: the images' limit,
            :data:`~medialedit.core.raster.image.MAX_PIXELS`.

        Returns
        -------
        EditDocument
            A document with no rotations yet.

        Raises
        ------
        FigureError
            For an unusable polygon (see :func:`~medialedit.core.shape.figure.figure_from_points`).
        DeformationError
            For a canvas size that is not positive, or above the pixel limit.
        """
        figure = figure_from_points(points)
        size = drawn_canvas(figure, size, max_pixels)
        return cls(figure, build_skeleton(figure), size=size, drawn=np.asarray(points, dtype=float).copy())

    # ------------------------------------------------------------------ state
    @property
    def figure(self) -> Figure:
        """The current figure (after the applied rotations)."""
        return (self._steps[self._applied - 1].cell if self._applied else self._initial).figure

    @property
    def skeleton(self) -> Skeleton:
        """The full skeleton of the current figure (built again when it is not among the last few used)."""
        cell = self._steps[self._applied - 1].cell if self._applied else self._initial
        return self._keeper.hold(cell.skeleton())

    @property
    def initial_figure(self) -> Figure:
        """The figure before any rotation."""
        return self._initial.figure

    @property
    def operations(self) -> tuple[Rotation | Bend | Reach, ...]:
        """The applied rotations in order (what a session stores)."""
        return tuple(s.rotation for s in self._steps[: self._applied])

    @property
    def steps(self) -> tuple[Step, ...]:
        """The applied steps in order (what rendering maps pixels back through)."""
        return tuple(self._steps[: self._applied])

    @property
    def can_undo(self) -> bool:
        """Whether a rotation is applied that :meth:`undo` would take back."""
        return self._applied > 0

    @property
    def can_redo(self) -> bool:
        """Whether an undone rotation is there for :meth:`redo`."""
        return self._applied < len(self._steps)

    # ------------------------------------------------------------------ editing
    def begin_preview(self, x: float, y: float, tx: float, ty: float, snap: float = 4.0) -> Cut:
        """The cut that :meth:`apply` would make for a rotation at (x, y) towards (tx, ty).

        Its ``figure_at(angle)`` is the fast preview. The document does not change; the last cut is kept, so
        the :meth:`apply` that ends a drag does not cut again.

        Parameters
        ----------
        x, y : float
            The click that names the joint, in pixels.
        tx, ty : float
            The target that names the side.
        snap : float, default 4.0
            The snap radius of the joint search (see :class:`Rotation`).

        Returns
        -------
        Cut
            The cut of the current figure.

        Raises
        ------
        SkeletonError, DeformationError
            As :meth:`apply` does.
        """
        skeleton = self.skeleton
        key = (float(x), float(y), float(tx), float(ty), float(snap))
        cached = self._preview
        if cached is not None and cached[0] is skeleton and cached[1] == key:
            return cached[2]
        joint = resolve_joint(skeleton, x, y, tx, ty, snap=float(snap))
        try:
            cut = cut_fragment(skeleton, joint)
        except GEOSException as err:
            raise DeformationError(f"the figure cannot be cut at ({x:.1f}, {y:.1f}): {err}") from None
        self._preview = (skeleton, key, cut)
        return cut

    def apply(self, rotation: Rotation | Bend | Reach) -> bool:
        """Snap the joint, choose the side, rotate, rebuild the skeleton, and record the step.

        This is what "apply" means everywhere in medialedit (see the glossary in docs/architecture.md). Any
        redo history is dropped. A turn by 0 degrees (or a whole turn) is a no-op, not a step. A rotation that
        undoes the last step (its click in that step's joint disk, its target on the part that step turned, the
        opposite angle) turns that part back around the same joint: the figure and skeleton before that step
        come back exactly, and the picture renders as it was.

        Parameters
        ----------
        rotation : Rotation, Bend or Reach
            The operation (a bend or a reach is one step too: see :mod:`medialedit.core.edit.operations`).

        Returns
        -------
        bool
            True when a step was recorded, False for a zero turn (nothing changed).

        Raises
        ------
        SkeletonError, DeformationError
            When the click is far from the skeleton or the rotation is refused; the document then stays
            exactly as it was.
        """
        if isinstance(rotation, Bend | Reach):  # one chained operation, one step (core/edit/operations.py)
            return self._push(rotation.make_step(self))
        if not isinstance(rotation, Rotation):
            raise DeformationError("apply() needs a Rotation, a Bend or a Reach")
        angle = wrap_angle(check_angle(rotation.angle))
        if angle == 0.0:
            return False
        step = undoing_step(self._steps[: self._applied], self._initial, rotation, angle)
        if step is None:
            cut = self.begin_preview(rotation.x, rotation.y, rotation.tx, rotation.ty, rotation.snap)
            step = rotation_step(rotation, cut, angle, self._keeper)
        return self._push(step)

    def _push(self, step: Step | None) -> bool:
        """Record ``step`` after the applied ones, dropping the redo history; False (nothing done) for None."""
        if step is None:
            return False
        del self._steps[self._applied :]
        self._steps.append(step)
        self._applied += 1
        return True

    def undo(self) -> None:
        """Go back one rotation (no-op at the start)."""
        if self._applied > 0:
            self._applied -= 1

    def redo(self) -> None:
        """Re-apply the last undone rotation (no-op when there is none)."""
        if self._applied < len(self._steps):
            self._applied += 1

    def snapshot(self) -> EditDocument:
        """A copy to change while this document is read elsewhere (e.g. rendered on another thread).

        The copy shares everything immutable (source, mask, figures, skeletons, steps, the few skeletons held
        alive) and has its own history list and render caches, so :meth:`apply`, :meth:`undo` and :meth:`redo`
        on it leave this document as it is. It is cheap: no geometry is copied.

        Returns
        -------
        EditDocument
            The copy, in the same state (the same figure, skeleton and operations, and the same redo steps).
        """
        twin = object.__new__(type(self))
        twin.__dict__.update(self.__dict__)
        twin._steps = list(self._steps)
        # a list of the items first: another thread may add to the cache meanwhile (copying is then still whole)
        items = list(self.render_cache.items())
        twin.render_cache = {k: dict(v) if isinstance(v, dict) else v for k, v in items}
        return twin

    # ------------------------------------------------------------------ sessions
    def session_dict(self) -> dict[str, Any]:
        """The session as a JSON-ready dict (see :meth:`save_session`).

        Returns
        -------
        dict
            Format name and version, canvas size, source (absolute path and SHA-256) or drawn polygon, mask
            options and operations.
        """
        return _session.session_dict(self)

    def save_session(self, path: str | os.PathLike) -> None:
        """Write the session as JSON, atomically.

        The source path is stored absolute and relative to the session's folder; loading tries the relative
        one first (a moved folder still works).

        Parameters
        ----------
        path : str or os.PathLike
            The session file.

        Raises
        ------
        SessionError
            When the document has neither a source image file nor a drawn polygon.
        MedialEditError
            When the file cannot be written.
        """
        _session.save_session(self, path)

    @classmethod
    def load_session(cls, path: str | os.PathLike, *, max_pixels: int | None = None) -> EditDocument:
        """Read a session file and replay it.

        Parameters
        ----------
        path : str or os.PathLike
            The session file: a regular file of at most :data:`~medialedit.core.edit.session.MAX_SESSION_BYTES` bytes.
        max_pixels : int or None, default None
            The limit on the source image's or the drawn canvas's pixels; None: the images' default limit.

        Returns
        -------
        EditDocument
            The document with every operation of the session applied.

        Raises
        ------
        SessionError
            For an unreadable, oversized, broken or newer file, a missing or changed source image, or an
            operation that cannot be replayed.
        """
        return _session.load_session(cls, path, max_pixels)


__all__ = ["CANVAS_MARGIN", "MIN_CANVAS", "SESSION_FORMAT", "SESSION_VERSION", "EditDocument", "Rotation", "Step"]
