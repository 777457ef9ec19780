"""The edit document: a figure (from an image or drawn by hand), its skeleton, and the rotations applied.

Every state (figure + full skeleton) is kept, so undo and redo restore exactly the earlier objects, with no
re-computation and no drift. Sessions are JSON files holding what is needed to replay the edits: the source
image's path and SHA-256 checksum (or the hand-drawn polygon), the mask options and the operations.

Coordinates are image coordinates (x = column, y = row, pixel centres at integers); angles in degrees,
positive = counter-clockwise as seen on screen.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from shapely.errors import GEOSException

from medialedit.core.deform import Cut, check_angle, cut_fragment, resolve_joint
from medialedit.core.errors import DeformationError, MedialEditError, SessionError
from medialedit.core.files import write_text_atomic
from medialedit.core.medial.skeleton import Skeleton, build_skeleton
from medialedit.core.shape.figure import Figure, figure_from_points
from medialedit.core.shape.geometry import wrap_angle

if TYPE_CHECKING:
    from medialedit.core.raster.image import MaskOptions, SourceImage

#: Format name and the newest session format version this code reads and writes.
SESSION_FORMAT = "medialedit-session"
SESSION_VERSION = 1
#: Smallest canvas (px) given to a drawn polygon without an image, and its margin around the polygon.
MIN_CANVAS = 256
CANVAS_MARGIN = 32


@dataclass(frozen=True)
class Rotation:
    """One rotation as the user gave it: joint near (x, y), the side holding the skeleton point nearest
    (tx, ty), turned by ``angle`` degrees (screen counter-clockwise). Raises :class:`DeformationError` for
    NaN, infinite or non-numeric values."""

    x: float
    y: float
    tx: float
    ty: float
    angle: float

    def __post_init__(self) -> None:
        for name in ("x", "y", "tx", "ty", "angle"):
            value = getattr(self, name)
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise DeformationError(f"rotation {name} must be a number, got {value!r}") from None
            if not math.isfinite(number):
                raise DeformationError(f"rotation {name} must be a finite number, got {value!r}")
            object.__setattr__(self, name, number)

    def as_dict(self) -> dict[str, float]:
        return {"x": self.x, "y": self.y, "tx": self.tx, "ty": self.ty, "angle": self.angle}


@dataclass(frozen=True)
class Step:
    """One applied rotation and what it produced: the cut of the previous figure, the angle (in (-180, 180]),
    and the new figure with its rebuilt skeleton. Rendering maps pixels back through the steps."""

    rotation: Rotation
    cut: Cut
    angle: float
    figure: Figure
    skeleton: Skeleton


class EditDocument:
    """A figure with its full skeleton and its history of rotations.

    Attributes: ``source`` (the :class:`SourceImage` or ``None``), ``mask_options``, ``mask`` ((H, W) bool of
    the source, or ``None``), ``drawn`` (the hand-drawn polygon (N, 2) or ``None``), ``size`` (width,
    height) of the canvas. ``figure``, ``skeleton`` and ``operations`` follow undo and redo.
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
        self._initial = (figure, skeleton)
        self._steps: list[Step] = []
        self._applied = 0
        # the last cut made, for the skeleton it was made on (a drag's release applies the same cut)
        self._preview: tuple[Skeleton, tuple, Cut] | None = None
        #: caches of derived pictures (background fill, ...), owned by medialedit.core.output.render
        self.render_cache: dict[str, Any] = {}

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_image(
        cls, path: str | os.PathLike, mask_options: MaskOptions | None = None, *, max_pixels: int | None = None
    ) -> EditDocument:
        """Read the image at ``path``, mask it, trace its boundary and build the skeleton.

        ``max_pixels`` overrides :func:`read_image`'s limit. Raises :class:`ImageError`, :class:`FigureError`
        or :class:`SkeletonError` from those stages.
        """
        from medialedit.core.raster.boundary import trace_boundary
        from medialedit.core.raster.image import MaskOptions, read_image

        options = mask_options if mask_options is not None else MaskOptions()
        source = read_image(str(path)) if max_pixels is None else read_image(str(path), max_pixels=max_pixels)
        mask = options.apply(source)
        boundary = trace_boundary(mask)
        skeleton = build_skeleton(boundary.figure)
        return cls(
            boundary.figure,
            skeleton,
            size=(source.width, source.height),
            source=source,
            mask_options=options,
            mask=mask,
            dropped_pixels=boundary.dropped_pixels,
            filled_pixels=int(getattr(boundary, "filled_pixels", 0)),
        )

    @classmethod
    def from_polygon(cls, points: np.ndarray | list, size: tuple[int, int] | None = None) -> EditDocument:
        """A document on a hand-drawn polygon (N, 2) in canvas coordinates; ``size`` (width, height) of the
        blank canvas, by default the polygon's extent plus a margin (at least ``MIN_CANVAS`` px a side).

        Raises :class:`FigureError` for an unusable polygon (see ``figure_from_points``).
        """
        figure = figure_from_points(points)
        drawn = np.asarray(points, dtype=float).copy()
        if size is None:
            minx, miny, maxx, maxy = figure.bounds
            size = (
                max(MIN_CANVAS, math.ceil(max(maxx, 0.0)) + CANVAS_MARGIN),
                max(MIN_CANVAS, math.ceil(max(maxy, 0.0)) + CANVAS_MARGIN),
            )
        w, h = (int(v) for v in size)
        if w < 1 or h < 1:
            raise DeformationError(f"the canvas size must be positive, got {w} x {h}")
        return cls(figure, build_skeleton(figure), size=(w, h), drawn=drawn)

    # ------------------------------------------------------------------ state
    @property
    def figure(self) -> Figure:
        return self._steps[self._applied - 1].figure if self._applied else self._initial[0]

    @property
    def skeleton(self) -> Skeleton:
        return self._steps[self._applied - 1].skeleton if self._applied else self._initial[1]

    @property
    def initial_figure(self) -> Figure:
        return self._initial[0]

    @property
    def operations(self) -> tuple[Rotation, ...]:
        return tuple(s.rotation for s in self._steps[: self._applied])

    @property
    def steps(self) -> tuple[Step, ...]:
        """The applied steps in order (what rendering maps pixels back through)."""
        return tuple(self._steps[: self._applied])

    @property
    def can_undo(self) -> bool:
        return self._applied > 0

    @property
    def can_redo(self) -> bool:
        return self._applied < len(self._steps)

    # ------------------------------------------------------------------ editing
    def begin_preview(self, x: float, y: float, tx: float, ty: float) -> Cut:
        """The cut that :meth:`apply` would make for a rotation at (x, y) towards (tx, ty); its
        ``figure_at(angle)`` is the fast preview. Raises like :meth:`apply`; the document does not change."""
        skeleton = self.skeleton
        key = (float(x), float(y), float(tx), float(ty))
        cached = self._preview
        if cached is not None and cached[0] is skeleton and cached[1] == key:
            return cached[2]
        joint = resolve_joint(skeleton, x, y, tx, ty)
        try:
            cut = cut_fragment(skeleton, joint)
        except GEOSException as err:
            raise DeformationError(f"the figure cannot be cut at ({x:.1f}, {y:.1f}): {err}") from None
        self._preview = (skeleton, key, cut)
        return cut

    def apply(self, rotation: Rotation) -> None:
        """Snap the joint, choose the side, rotate, rebuild the skeleton, and record the step.

        Any redo history is dropped. On refusal (a :class:`MedialEditError`) the document stays exactly as it
        was.
        """
        if not isinstance(rotation, Rotation):
            raise DeformationError("apply() needs a Rotation")
        angle = check_angle(rotation.angle)
        cut = self.begin_preview(rotation.x, rotation.y, rotation.tx, rotation.ty)
        try:
            figure = cut.result(angle)
            skeleton = build_skeleton(figure)
        except GEOSException as err:
            raise DeformationError(f"the rotation at ({rotation.x:.1f}, {rotation.y:.1f}) failed: {err}") from None
        step = Step(rotation, cut, wrap_angle(angle), figure, skeleton)
        del self._steps[self._applied :]
        self._steps.append(step)
        self._applied += 1

    def undo(self) -> None:
        """Go back one rotation (no-op at the start)."""
        if self._applied > 0:
            self._applied -= 1

    def redo(self) -> None:
        """Re-apply the last undone rotation (no-op when there is none)."""
        if self._applied < len(self._steps):
            self._applied += 1

    # ------------------------------------------------------------------ sessions
    def session_dict(self) -> dict[str, Any]:
        """The session as a JSON-ready dict (see :meth:`save_session`)."""
        source = None
        if self.source is not None and self.source.path is not None:
            source = {"path": str(Path(self.source.path).resolve()), "sha256": _sha256(self.source.path)}
        return {
            "format": SESSION_FORMAT,
            "version": SESSION_VERSION,
            "size": list(self.size),
            "source": source,
            "mask_options": self.mask_options.to_dict() if self.mask_options is not None else None,
            "drawn": self.drawn.tolist() if self.drawn is not None else None,
            "operations": [op.as_dict() for op in self.operations],
        }

    def save_session(self, path: str | os.PathLike) -> None:
        """Write the session as JSON, atomically. The source path is stored absolute and relative to the
        session's folder; loading tries the relative one first (a moved folder still works)."""
        data = self.session_dict()
        if self.source is None and self.drawn is None:
            raise SessionError("this document has neither a source image file nor a drawn polygon to save")
        if data["source"] is not None:
            folder = Path(path).resolve().parent
            data["source"]["relative"] = os.path.relpath(data["source"]["path"], folder)
        write_text_atomic(path, json.dumps(data, indent=1) + "\n")

    @classmethod
    def load_session(cls, path: str | os.PathLike) -> EditDocument:
        """Read a session file and replay it. Raises :class:`SessionError` for an unreadable, broken or newer
        file, a missing or changed source image, or an operation that cannot be replayed."""
        try:
            text = Path(path).read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as err:
            raise SessionError(f"cannot read session {path}: {getattr(err, 'strerror', None) or err}") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise SessionError(f"session {path} is not valid JSON (line {err.lineno}): {err.msg}") from None
        try:
            return cls._from_session_dict(data, Path(path))
        except SessionError:
            raise
        except MedialEditError as err:
            raise SessionError(f"session {path}: {err}") from None

    @classmethod
    def _from_session_dict(cls, data: Any, path: Path) -> EditDocument:
        if not isinstance(data, dict) or data.get("format") != SESSION_FORMAT:
            raise SessionError(f"{path} is not a medialedit session file")
        version = data.get("version")
        if not isinstance(version, int) or isinstance(version, bool) or version < 1:
            raise SessionError(f"session {path} has a broken format version: {version!r}")
        if version > SESSION_VERSION:
            raise SessionError(
                f"session {path} has format version {version}, newer than this medialedit reads "
                f"({SESSION_VERSION}): update medialedit"
            )
        ops = data.get("operations")
        if not isinstance(ops, list):
            raise SessionError(f"session {path} has no list of operations")
        rotations = []
        for i, op in enumerate(ops):
            if not isinstance(op, dict) or set(op) != {"x", "y", "tx", "ty", "angle"}:
                raise SessionError(f"session {path}: operation {i + 1} is broken")
            if not all(isinstance(v, int | float) and not isinstance(v, bool) for v in op.values()):
                raise SessionError(f"session {path}: operation {i + 1} has a non-numeric value")
            rotations.append(Rotation(**op))
        source, drawn = data.get("source"), data.get("drawn")
        if source is not None:
            doc = cls.from_image(_find_source(source, path), _mask_options(data.get("mask_options"), path))
        elif drawn is not None:
            size = data.get("size")
            if not (isinstance(size, list) and len(size) == 2 and all(isinstance(v, int) for v in size)):
                raise SessionError(f"session {path} has a broken canvas size")
            doc = cls.from_polygon(drawn, size=(size[0], size[1]))
        else:
            raise SessionError(f"session {path} has neither a source image nor a drawn polygon")
        for i, rotation in enumerate(rotations):
            try:
                doc.apply(rotation)
            except MedialEditError as err:
                raise SessionError(f"session {path}: operation {i + 1} cannot be replayed: {err}") from None
        return doc


def _sha256(path: str | os.PathLike) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _find_source(source: Any, session: Path) -> str:
    """The source image file of a session, checked against its stored checksum."""
    if not isinstance(source, dict) or not isinstance(source.get("sha256"), str):
        raise SessionError(f"session {session} has a broken source entry")
    candidates = []
    if isinstance(source.get("relative"), str):
        candidates.append(session.resolve().parent / source["relative"])
    if isinstance(source.get("path"), str):
        candidates.append(Path(source["path"]))
    existing = [c for c in candidates if c.is_file()]
    if not existing:
        name = source.get("path") or source.get("relative")
        raise SessionError(f"session {session}: the source image {name} is missing")
    for candidate in existing:
        if _sha256(candidate) == source["sha256"]:
            return str(candidate)
    raise SessionError(
        f"session {session}: the source image {existing[0]} has changed since the session was saved "
        "(checksum mismatch)"
    )


def _mask_options(value: Any, session: Path) -> MaskOptions:
    from medialedit.core.raster.image import MaskOptions

    if value is None:
        return MaskOptions()
    names = {f.name for f in dataclasses.fields(MaskOptions)}
    if not isinstance(value, dict) or not set(value) <= names:
        raise SessionError(f"session {session} has broken mask options")
    try:
        return MaskOptions.from_dict(value)
    except MedialEditError as err:
        raise SessionError(f"session {session} has broken mask options: {err}") from None
