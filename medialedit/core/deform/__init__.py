"""The deformation stage: joints on the skeleton, the cut at a joint, the rotation of the cut-off part.

Public surface: :class:`Joint`, :func:`snap_joint`, :func:`choose_side`, :func:`resolve_joint` (which point and
side a rotation turns), :func:`pick` and :class:`Selection` (the editor's question "what would a click here
pick, and what would move"), :class:`Cut`, :func:`cut_fragment` and :func:`rotate_fragment` (the cut and the
new figure), :func:`check_angle`; bending along a limb (:func:`cut_bend`, :class:`BendCut`, :func:`bend_links`)
and reaching with two joints (:func:`cut_reach`, :class:`ReachCut`, :func:`two_link`), both a
:class:`ChainCut` of joints along one branch cut in one pass (:func:`cut_chain`, :class:`ChainPose`).
"""

from medialedit.core.deform.bend import MAX_BEND, MIN_LINKS, BendCut, bend_links, bend_weights, cut_bend
from medialedit.core.deform.chain import ChainCut, ChainPose, cut_chain
from medialedit.core.deform.cut import DISK_CHORD_ERROR, Cut, cut_fragment, rotate_fragment
from medialedit.core.deform.fragment import fragment_segments, rest_arc_degrees
from medialedit.core.deform.hover import Hovered, hover
from medialedit.core.deform.joint import (
    MIN_JOINT_RADIUS,
    MIN_REST_ARC,
    Joint,
    check_angle,
    check_finite,
    choose_side,
    resolve_joint,
    snap_joint,
)
from medialedit.core.deform.pick import Selection, pick
from medialedit.core.deform.reach import ReachCut, ReachSolution, cut_reach, two_link
from medialedit.core.deform.split import split_at

__all__ = [
    "DISK_CHORD_ERROR",
    "MAX_BEND",
    "MIN_JOINT_RADIUS",
    "MIN_LINKS",
    "MIN_REST_ARC",
    "BendCut",
    "ChainCut",
    "ChainPose",
    "Cut",
    "Hovered",
    "Joint",
    "ReachCut",
    "ReachSolution",
    "Selection",
    "bend_links",
    "bend_weights",
    "check_angle",
    "check_finite",
    "choose_side",
    "cut_bend",
    "cut_chain",
    "cut_fragment",
    "cut_reach",
    "fragment_segments",
    "hover",
    "pick",
    "resolve_joint",
    "rest_arc_degrees",
    "rotate_fragment",
    "snap_joint",
    "split_at",
    "two_link",
]
