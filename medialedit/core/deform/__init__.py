"""The deformation stage: joints on the skeleton, the cut at a joint, the rotation of the cut-off part.

Public surface: :class:`Joint`, :func:`snap_joint`, :func:`choose_side`, :func:`resolve_joint` (which point and
side a rotation turns), :func:`pick` and :class:`Selection` (the editor's question "what would a click here
pick, and what would move"), :class:`Cut`, :func:`cut_fragment` and :func:`rotate_fragment` (the cut and the
new figure), :func:`check_angle`.
"""

from medialedit.core.deform.cut import DISK_CHORD_ERROR, Cut, cut_fragment, rotate_fragment, split_at
from medialedit.core.deform.hover import Hovered, hover
from medialedit.core.deform.joint import (
    MIN_JOINT_RADIUS,
    MIN_REST_ARC,
    Joint,
    check_angle,
    check_finite,
    choose_side,
    fragment_segments,
    resolve_joint,
    rest_arc_degrees,
    snap_joint,
)
from medialedit.core.deform.pick import Selection, pick

__all__ = [
    "DISK_CHORD_ERROR",
    "MIN_JOINT_RADIUS",
    "MIN_REST_ARC",
    "Cut",
    "Hovered",
    "Joint",
    "Selection",
    "check_angle",
    "check_finite",
    "choose_side",
    "cut_fragment",
    "fragment_segments",
    "hover",
    "pick",
    "resolve_joint",
    "rest_arc_degrees",
    "rotate_fragment",
    "snap_joint",
    "split_at",
]
