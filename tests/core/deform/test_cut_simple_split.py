"""split_at without overlays (medialedit.core.deform.split._simple_split): when the cut component has no hole and
both closed arcs are simple, the moving part and the rest are the closed arcs themselves. Oracle: the overlay
path (``closed arc ∩ component`` and ``figure − moving``, forced by switching the shortcut off) over random
joints and targets of real silhouettes and of a figure with several components; the pieces cover the same
regions (symmetric differences of no area), tile the figure, and a component with a hole still goes through the
overlays."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Polygon, box

import medialedit.core.deform.split as split_module
from medialedit.core.deform import cut_fragment, resolve_joint
from medialedit.core.deform.thinning import THIN_TOLERANCE
from medialedit.core.errors import MedialEditError
from medialedit.core.medial import build_skeleton
from medialedit.core.raster import figure_mask, read_image, trace_boundary

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"


def _figure(name: str):
    if name == "two bars":
        return MultiPolygon([box(10, 10, 200, 40), box(10, 80, 120, 110)])
    if name == "skimage horse":  # a silhouette nobody here drew, with a hole
        from skimage import data

        return trace_boundary(~data.horse().astype(bool)).figure
    return trace_boundary(figure_mask(read_image(EXAMPLES / f"{name}.png"))).figure


FIGURES = {name: _figure(name) for name in ("hand", "lizard", "horse", "skimage horse", "two bars")}
SKELETONS = {name: build_skeleton(f) for name, f in FIGURES.items()}


def _cut_both_ways(name: str, i: int, j: int):
    """(cut with the shortcut, cut through the overlays, whether the shortcut made the first), or None when the
    joint picked from the random numbers is refused."""
    sk = SKELETONS[name]
    pts = sk.points
    inner = pts[pts[:, 2] > 2.0]
    joint, target = inner[i % len(inner)], pts[j % len(pts)]
    original, made = split_module._simple_split, []
    with pytest.MonkeyPatch.context() as m:
        try:
            jt = resolve_joint(sk, float(joint[0]), float(joint[1]), float(target[0]), float(target[1]))
            m.setattr(split_module, "_simple_split", lambda *a: made.append(original(*a)) or made[-1])
            fast = cut_fragment(sk, jt)
        except MedialEditError:
            return None
        m.setattr(split_module, "_simple_split", lambda *a: None)
        slow = cut_fragment(sk, jt)
    return fast, slow, any(r is not None for r in made)


@given(st.sampled_from(sorted(FIGURES)), st.integers(0, 10**6), st.integers(0, 10**6))
@settings(deadline=None, max_examples=60)
def test_the_shortcut_cuts_the_same_pieces_as_the_overlays(name, i, j):
    out = _cut_both_ways(name, i, j)
    if out is None:
        return
    fast, slow, _ = out
    figure = FIGURES[name]
    assert shapely.symmetric_difference(fast.moving, slow.moving).area < 1e-6
    assert shapely.symmetric_difference(fast.rest, slow.rest).area < 1e-6
    # the two pieces tile the figure
    assert fast.moving.intersection(fast.rest).area < 1e-6
    assert abs(fast.moving.area + fast.rest.area - figure.area) < 1e-6 * figure.area
    assert fast.moving.is_valid and fast.rest.is_valid
    # oriented as the overlays orient their results (their rings are walked by renderers and tests alike)
    for a, b in ((fast.moving, slow.moving), (fast.rest, slow.rest)):
        ours = [p.exterior.is_ccw for p in shapely.get_parts(a)]
        theirs = [p.exterior.is_ccw for p in shapely.get_parts(b)]
        assert set(ours) == set(theirs) == {False}
    for angle in (25.0, -40.0):
        # the same union; thinned, each within THIN_TOLERANCE of it (the rings may start elsewhere)
        a, b = fast.result(angle, thin=False), slow.result(angle, thin=False)
        assert shapely.symmetric_difference(a, b).area < 1e-6
        assert fast.result(angle).hausdorff_distance(slow.result(angle)) <= 2 * THIN_TOLERANCE


def test_most_cuts_of_real_figures_take_the_shortcut_and_agree():
    """Seeded joints of every figure: the shortcut is taken for most cuts (it is the common case, so the property
    test above compares it with the overlays), and its pieces are the overlays' pieces."""
    rng = np.random.default_rng(5)
    taken = tried = 0
    for name in sorted(FIGURES):
        for i, j in rng.integers(0, 10**6, size=(12, 2)).tolist():
            out = _cut_both_ways(name, i, j)
            if out is None:
                continue
            fast, slow, shortcut = out
            tried += 1
            taken += shortcut
            assert shapely.symmetric_difference(fast.moving, slow.moving).area < 1e-6
            assert shapely.symmetric_difference(fast.rest, slow.rest).area < 1e-6
    assert tried >= 30 and taken >= 0.6 * tried


def _split(figure):
    return split_module.split_at(figure, (200.0, 20.0), 20.0, np.array([200.0, 0.0]), np.array([200.0, 40.0]),
                               np.array([1.0, 0.0]))


def test_the_shortcut_on_a_bar_with_holes_and_several_components(monkeypatch):
    taken = []
    original = split_module._simple_split
    monkeypatch.setattr(split_module, "_simple_split", lambda *a: taken.append(original(*a)) or taken[-1])
    bar = box(0, 0, 300, 40)
    moving, rest, _ = _split(bar)
    assert taken[-1] is not None
    assert moving.equals(box(200, 0, 300, 40)) and rest.equals(box(0, 0, 200, 40))
    # holes on both sides of the cut go with their side
    hole_moving, hole_rest = box(250, 15, 260, 25), box(50, 10, 70, 30)
    holed = Polygon(bar.exterior.coords, [hole_moving.exterior.coords, hole_rest.exterior.coords])
    moving, rest, _ = _split(holed)
    assert taken[-1] is not None
    assert moving.is_valid and moving.equals(box(200, 0, 300, 40).difference(hole_moving))
    assert rest.is_valid and rest.equals(box(0, 0, 200, 40).difference(hole_rest))
    # several components: the other ones stay in the rest as they are
    two = MultiPolygon([bar, box(0, 100, 50, 150)])
    moving, rest, _ = _split(two)
    assert taken[-1] is not None
    assert moving.equals(box(200, 0, 300, 40))
    assert rest.is_valid and rest.equals(MultiPolygon([box(0, 0, 200, 40), box(0, 100, 50, 150)]))


def test_a_hole_on_a_radius_goes_through_the_overlays(monkeypatch):
    """A hole that the radius O-C2 runs into (a disk that is not truly inscribed): the shortcut declines and the
    overlays cut the hole's piece off; a cut on a hole's own ring never takes the shortcut."""
    taken = []
    original = split_module._simple_split
    monkeypatch.setattr(split_module, "_simple_split", lambda *a: taken.append(original(*a)) or taken[-1])
    on_radius = Polygon(box(0, 0, 300, 40).exterior.coords, [box(198, 25, 202, 30).exterior.coords])
    moving, rest, _ = _split(on_radius)
    assert taken[-1] is None
    assert shapely.symmetric_difference(moving.union(rest), on_radius).area < 1e-9
    # C1 and C2 on a hole's ring (the base of a peninsula into the hole): the overlays decide
    taken.clear()
    ring_hole = Polygon(box(0, 0, 100, 100).exterior.coords, [box(20, 20, 80, 80).exterior.coords])
    try:
        split_module.split_at(ring_hole, (50.0, 10.0), 10.0, np.array([50.0, 0.0]), np.array([50.0, 20.0]),
                            np.array([1.0, 0.0]))
    except MedialEditError:  # whatever the overlays say, the shortcut was not asked
        pass
    assert taken == []
