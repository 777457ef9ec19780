"""The fallback of ``medial.voronoi.diagram_of`` when the native classification refuses a diagram: the raw
diagram it returns is classified in Python instead, with the same result; pinned down for the mutation run of
docs/testing.md.

Oracle: the diagram of the same input when the native classification accepts it.
"""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from medialedit import _native
from medialedit.core.medial import prepare_input
from medialedit.core.medial.voronoi import diagram_of, run_boost


class _Refusing:
    """The native core, with a classification that always refuses and hands back the raw diagram."""

    def __init__(self, core):
        self._core = core

    def __getattr__(self, name):
        return getattr(self._core, name)

    def kept_diagram(self, a, b, nxt, tol):
        return (False, run_boost(a, b))


@pytest.mark.skipif(_native.core is None, reason="the native core is not built")
@pytest.mark.parametrize(
    "fig",
    [shapely.box(0, 0, 40, 10), shapely.box(0, 0, 30, 30).difference(shapely.box(10, 10, 20, 20))],
    ids=["box", "holed"],
)
def test_a_refused_native_classification_falls_back_to_the_same_diagram(fig, monkeypatch):
    inp = prepare_input(fig)
    want = diagram_of(inp)
    monkeypatch.setattr(_native, "core", _Refusing(_native.core))
    got = diagram_of(inp)
    for name in ("vertices", "pieces", "piece_sites", "curved"):
        assert np.array_equal(getattr(got, name), getattr(want, name)), name
    assert tuple(got.bare_counts) == tuple(want.bare_counts)
