"""The user's errors (medialedit.core.errors): every kind is raised by the stage it belongs to, with one line
for a person; and :func:`shorten` keeps such lines short whatever value they echo."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import shapely

import medialedit.core as core
from medialedit.core import errors
from medialedit.core.errors import (
    DeformationError,
    FigureError,
    ImageError,
    MedialEditError,
    SessionError,
    SkeletonError,
    shorten,
)

CORE = Path(core.__file__).resolve().parent


def _raiser(info: pytest.ExceptionInfo) -> Path:
    """The file of the frame that raised the exception, relative to medialedit/core."""
    tb = info.tb
    while tb.tb_next is not None:
        tb = tb.tb_next
    return Path(tb.tb_frame.f_code.co_filename).resolve().relative_to(CORE)


def _image(tmp_path):
    from medialedit.core.raster import read_image

    bad = tmp_path / "not-an-image.png"
    bad.write_bytes(b"plain text, no pixels")
    read_image(bad)


def _mask(tmp_path):
    from medialedit.core.raster import SourceImage, figure_mask

    figure_mask(SourceImage.from_array(np.full((8, 8), 255, np.uint8)))


def _figure(tmp_path):
    from medialedit.core.shape import figure_from_points

    figure_from_points([(0, 0), (1, 1), (2, 2)])


def _skeleton(tmp_path):
    from medialedit.core.medial import build_skeleton, check_skeleton

    sk = build_skeleton(shapely.box(0, 0, 10, 4))
    check_skeleton(dataclasses.replace(sk, node_degree=sk.node_degree + 1))


def _joint(tmp_path):
    from medialedit.core.deform import snap_joint
    from medialedit.core.medial import build_skeleton

    snap_joint(build_skeleton(shapely.box(0, 0, 10, 4)), 500.0, 500.0)


def _deformation(tmp_path):
    from medialedit.core.deform import Joint, choose_side, cut_fragment, snap_joint
    from medialedit.core.medial import build_skeleton

    ring = shapely.Polygon([(0, 0), (100, 0), (100, 100), (0, 100)], [[(20, 20), (80, 20), (80, 80), (20, 80)]])
    sk = build_skeleton(ring)
    p = snap_joint(sk, 50.0, 10.0)
    cut_fragment(sk, Joint(p, choose_side(sk, p, 90.0, 10.0)))


def _session(tmp_path):
    from medialedit.core.edit import EditDocument

    path = tmp_path / "s.json"
    path.write_text('{"format": "something else"}')
    EditDocument.load_session(path)


def _write(tmp_path):
    from medialedit.core.files import write_text_atomic

    write_text_atomic(tmp_path / "no such folder" / "out.txt", "x")


@pytest.mark.parametrize(
    "trigger, kind, stage",
    [
        (_image, ImageError, "raster"),
        (_mask, ImageError, "raster"),
        (_figure, FigureError, "shape"),
        (_skeleton, SkeletonError, "medial"),
        (_joint, SkeletonError, "deform"),
        (_deformation, DeformationError, "deform"),
        (_session, SessionError, "edit"),
        (_write, MedialEditError, "files"),
    ],
    ids=lambda v: getattr(v, "__name__", str(v)),
)
def test_each_kind_is_raised_by_its_stage_with_one_line(tmp_path, trigger, kind, stage):
    with pytest.raises(MedialEditError) as info:
        trigger(tmp_path)
    err = info.value
    assert isinstance(err, kind)
    assert _raiser(info).parts[0] == stage
    text = str(err)
    assert text and "\n" not in text and text == text.strip() and len(text) < 400
    assert "Traceback" not in text


def test_the_kinds_are_distinct_and_all_user_errors():
    kinds = [ImageError, FigureError, SkeletonError, DeformationError, SessionError]
    for k in kinds:
        assert k.__mro__[1] is MedialEditError  # direct children: catching one never catches another
    assert set(core.__all__) >= {k.__name__ for k in [MedialEditError, *kinds]}
    assert {k.__name__ for k in kinds} <= set(dir(errors))


@pytest.mark.parametrize(
    "value, expected",
    [
        (12, "12"),
        (2.5, "2.5"),
        (True, "True"),
        ("ab", "'ab'"),
        (None, "None"),
        ("x" * 40, "'" + "x" * 39 + "... (42 characters)"),
        ("x" * 38, "'" + "x" * 38 + "'"),
    ],
)
def test_shorten_keeps_short_values_and_cuts_long_ones(value, expected):
    assert shorten(value) == expected


def test_shorten_never_echoes_a_huge_number():
    import sys

    big = 10 ** (sys.get_int_max_str_digits() + 10) if hasattr(sys, "get_int_max_str_digits") else 10**5000
    text = shorten(big)
    assert len(text) < 80 and ("digits" in text or "characters" in text)
    assert shorten(list(range(100)), limit=10) == "[0, 1, 2, ... (390 characters)"
