"""The two ways a non-integer figure reaches the integer grid (``medial.segments``): rounded as it is when that
copy is valid, GEOS's snap rounding (``shapely.set_precision``) only otherwise; pinned down for the mutation run
of docs/testing.md.

Oracles: shapely (the figure itself, ``make_valid``, Hausdorff distances) and a spy on ``shapely.set_precision``.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit import _native
from medialedit.core.errors import SkeletonError
from medialedit.core.medial import prepare_input, segment_problems, segments

# within half a grid step of the figure in x and y
_GRID = 0.5 / 1024 * np.sqrt(2) + 1e-12


@pytest.fixture(params=["native", "pure"])
def path(request, monkeypatch):
    """Both ways of making the integer input: the native core when built, and the Python steps."""
    if request.param == "pure":
        monkeypatch.setattr(_native, "core", None)
    elif _native.core is None:
        pytest.skip("the native core is not built")
    return request.param


def _spy_on_snap_rounding(monkeypatch) -> list[int]:
    calls: list[int] = []
    real = shapely.set_precision

    def spy(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(shapely, "set_precision", spy)
    return calls


def test_a_valid_large_float_figure_is_rounded_without_snap_rounding(path, monkeypatch):
    # large enough that the same coordinates divided (instead of multiplied) by 1024 still make a valid polygon
    fig = shapely.Polygon([(0.5, 0.25), (3000.5, 0.25), (3000.5, 2000.75), (1200.125, 900.5), (0.5, 2000.75)])
    assert fig.is_valid
    calls = _spy_on_snap_rounding(monkeypatch)
    inp = prepare_input(fig)
    assert calls == []
    assert inp.scale == 1024.0 and inp.n == 5
    assert shapely.hausdorff_distance(inp.figure, fig) <= _GRID
    assert np.abs(inp.vertices / 1024.0 - np.array([3000.5, 2000.75])).min(axis=0).max() <= 0.5 / 1024
    assert segment_problems(*inp.segments()) == []


def test_an_invalid_float_figure_is_snap_rounded_where_it_lies(path, monkeypatch):
    # a bowtie far from the origin: scaled about (0, 0), repaired, then snapped; it must stay where it is
    bow = shapely.Polygon([(500.5, 300.25), (1500.5, 1300.25), (1500.5, 300.25), (500.5, 1300.25)])
    assert not bow.is_valid
    calls = _spy_on_snap_rounding(monkeypatch)
    inp = prepare_input(bow)
    assert len(calls) == 1
    assert inp.scale == 1024.0 and inp.figure.is_valid
    repaired = shapely.make_valid(bow)
    assert shapely.hausdorff_distance(inp.figure, repaired) <= _GRID
    assert inp.figure.area == pytest.approx(repaired.area, rel=1e-5)
    assert segment_problems(*inp.segments()) == []


def test_an_outline_still_broken_after_repair_is_refused_naming_the_first_problem(monkeypatch):
    # no figure is known to stay broken after snap rounding; checks that always fail stand in
    monkeypatch.setattr(segments, "_split_and_check", lambda inp: (inp, ["first problem", "second problem"]))
    monkeypatch.setattr(segments, "_native_input", lambda *args: None)
    words = r"^the figure's outline is broken even after repair \(first problem\)$"
    for fig in (shapely.box(0.5, 0, 8, 5), shapely.box(0, 0, 8, 5)):
        with pytest.raises(SkeletonError, match=words):
            prepare_input(fig)
