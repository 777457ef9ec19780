"""The side check of the skeleton's invariants (``medial.checks``), second round of the mutation run of
docs/testing.md: swapped piece sites are caught on a large figure (sides of hundreds of millions of px^2) and on
a thin one far from the origin (sides below the figure's coordinates).

Oracle: a correct skeleton passes, the same skeleton with every piece's (left, right) sites swapped must fail.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import shapely

from medialedit.core.errors import SkeletonError
from medialedit.core.medial import build_skeleton, check_skeleton


@pytest.mark.parametrize(
    "fig",
    [shapely.box(0, 0, 90000, 10000), shapely.box(5000, 3000, 5040, 3001)],
    ids=["large", "thin-and-far"],
)
def test_swapped_sites_are_caught_whatever_the_size_of_the_figure(fig):
    sk = build_skeleton(fig)
    check_skeleton(sk)
    assert not sk.site_is_point[sk.piece_sites].all()
    swapped = dataclasses.replace(sk, piece_sites=sk.piece_sites[:, ::-1].copy())
    with pytest.raises(SkeletonError, match=r"^skeleton check failed: a piece's sites are not \(left, right\) of its"):
        check_skeleton(swapped)


def _h_shape() -> shapely.Polygon:
    return shapely.box(0, 0, 10, 60).union(shapely.box(40, 0, 50, 60)).union(shapely.box(10, 25, 40, 35))


def _refused_exactly(sk, message: str) -> None:
    with pytest.raises(SkeletonError) as info:
        check_skeleton(sk)
    assert str(info.value) == f"skeleton check failed: {message}"


def test_every_array_check_names_itself_in_full():
    h = build_skeleton(_h_shape())
    _refused_exactly(dataclasses.replace(h, piece_offsets=h.piece_offsets[:-1]), "offset arrays have wrong lengths")
    off = h.edge_offsets.copy()
    off[0] = -1  # the first edge one sample longer at the front: its own step is fine, the start is not 0
    words = "edge offsets are not increasing by at least two samples"
    _refused_exactly(dataclasses.replace(h, edge_offsets=off), words)
    pe = h.piece_edge.copy()
    pe[[0, -1]] = pe[[-1, 0]]
    _refused_exactly(dataclasses.replace(h, piece_edge=pe), "pieces are not in edge order")
    pts = h.points.copy()
    pts[3, 2] = -1e-3
    _refused_exactly(dataclasses.replace(h, points=pts), "a sample is not finite or has a negative radius")
    en = h.edge_nodes.copy()
    k = int(np.flatnonzero(en[:, 0] != en[:, 1])[0])
    en[k] = en[k, ::-1]
    _refused_exactly(dataclasses.replace(h, edge_nodes=en), "an edge does not run from its node u to its node v")
    deg = h.node_degree.copy()
    deg[-1] += 1
    _refused_exactly(dataclasses.replace(h, node_degree=deg), "node degrees do not match the edges")


def test_the_left_site_of_a_piece_is_checked_too_and_named_with_its_sample():
    h = build_skeleton(_h_shape())
    xy, r = h.points[:, :2], h.points[:, 2]
    seg = np.flatnonzero(~h.site_is_point)
    starts = h.piece_offsets[:-1]
    for p in range(len(h.piece_edge)):
        left = int(h.piece_sites[p, 0])
        # another segment site, parallel to the left one and farther from the piece: the radius check must see it
        for t in seg.tolist():
            if t == left:
                continue
            ps = h.piece_sites.copy()
            ps[p, 0] = t
            tampered = dataclasses.replace(h, piece_sites=ps)
            try:
                check_skeleton(tampered)
            except SkeletonError as err:
                if "distance to a site" not in str(err):
                    continue
                i = int(starts[p])
                s = h.sites[t]
                d = float(shapely.distance(shapely.LineString([s[0:2], s[2:4]]), shapely.Point(xy[i])))
                if abs(d - r[i]) <= 1e-6 * max(r[i], 1.0) or xy[i, 0] == xy[i, 1]:
                    continue  # the piece's first sample is not the one named
                assert str(err) == (f"skeleton check failed: radius {r[i]:.9g} at ({xy[i, 0]:.3f}, {xy[i, 1]:.3f})"
                                    f" but distance to a site {d:.9g}")
                return
    pytest.fail("no piece of the H could be given a wrong left site")
