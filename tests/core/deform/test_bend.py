"""Bending along a limb (issue 14): the analytic curl of a bar, the chord law, +A then -A, exact undo, refusals,
the lizard's curled tail without a notch, the texture following the curl, and sessions."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely
from PIL import Image
from shapely.geometry import Polygon, box

from medialedit.core.deform import Joint, bend_links, bend_weights, cut_bend
from medialedit.core.deform.stretch import snap_end
from medialedit.core.edit import Bend, EditDocument, Rotation, begin_bend
from medialedit.core.errors import DeformationError, MedialEditError, SessionError
from medialedit.core.medial import build_skeleton
from medialedit.core.output import render
from medialedit.core.shape import figure_from_points

ROOT = Path(__file__).resolve().parents[3]
BAR = [(20, 100), (420, 100), (420, 140), (20, 140)]  # 40 px wide, centre line y = 120
J, E, S, A = (120.0, 120.0), (320.0, 120.0), 200.0, 90.0  # the bent stretch: 200 px from x = 120


def geom_iou(a, b) -> float:
    return a.intersection(b).area / a.union(b).area


def analytic_curl(angle=A, s=S, half=20.0):
    """The straight part before J, the annular sector of centre-line radius s / angle, the rigid end turned."""
    t = math.radians(angle)
    big_r = s / t
    c = np.array([J[0], J[1] - big_r])  # screen-CCW (up the screen) for a positive angle
    u = np.linspace(0.0, t, 4000)

    def arc(rad):
        return np.column_stack([c[0] + rad * np.sin(u), c[1] + rad * np.cos(u)])

    sector = Polygon(np.vstack([arc(big_r + half), arc(big_r - half)[::-1]]))
    e = c + big_r * np.array([math.sin(t), math.cos(t)])
    d = np.array([math.cos(t), -math.sin(t)])  # the end's direction, turned by the angle on screen
    n = np.array([-d[1], d[0]])
    rest = 420.0 - E[0]
    end = Polygon([e + n * half, e + n * half + d * rest, e - n * half + d * rest, e - n * half])
    return shapely.union_all([box(20, J[1] - half, J[0], J[1] + half), sector, end]), e


@pytest.fixture(scope="module")
def bar():
    figure = figure_from_points(BAR)
    return figure, build_skeleton(figure)


def test_bar_curl_matches_the_analytic_answer_and_improves_with_k(bar):
    _, sk = bar
    oracle, _ = analytic_curl()
    default = bend_links(A)
    assert default >= 8 and A / default <= 5.0
    ious = {k: geom_iou(cut_bend(sk, *J, *E, k).result(A), oracle) for k in (8, default, 32)}
    assert ious[default] >= 0.97, ious
    assert ious[8] < ious[default] < ious[32], ious


def test_links_are_the_chords_of_one_arc(bar):
    """With A/(2k) at both ends and A/k between, the joints land on one circle, at equal chords, the first
    chord leaving J at A/(2k) and the tip turned by A in all."""
    _, sk = bar
    k = 12
    cut = cut_bend(sk, *J, *E, k)
    assert np.isclose(bend_weights(k).sum(), 1.0)
    frames = cut.chain.frames(cut.angles(A))
    placed = np.array([m @ c + t for (m, t), c in zip(frames[:-1], cut.chain.centres, strict=True)])
    chords = np.hypot(*np.diff(placed, axis=0).T)
    assert np.allclose(chords, S / k, atol=1e-6)
    big_r = (S / k) / (2 * math.sin(math.radians(A) / (2 * k)))
    centre = np.array([J[0], J[1] - big_r])
    assert np.allclose(np.hypot(*(placed - centre).T), big_r, atol=1e-6)
    tip = frames[-1][0]
    assert np.allclose(tip, [[0.0, 1.0], [-1.0, 0.0]], atol=1e-12)  # turned by 90 degrees counter-clockwise


def test_bend_and_back_gives_the_figure_back_and_undo_is_exact():
    doc = EditDocument.from_polygon(BAR, size=(460, 320))
    before, before_skeleton = doc.figure, doc.skeleton
    assert doc.apply(Bend(*J, *E, A))
    bent, bent_skeleton = doc.figure, doc.skeleton
    _, e = analytic_curl()
    assert doc.apply(Bend(*J, *e, -A))
    assert geom_iou(doc.figure, before) >= 0.98
    assert len(doc.steps) == 2
    doc.undo()
    assert doc.figure is bent and np.array_equal(doc.skeleton.points, bent_skeleton.points)
    doc.undo()
    assert doc.figure is before and np.array_equal(doc.skeleton.points, before_skeleton.points)
    doc.redo()
    assert doc.figure is bent
    assert not doc.apply(Bend(*J, *E, 0.0)) and doc.figure is bent  # a zero bend is no step


def test_one_bend_is_one_step_and_one_session_entry(tmp_path):
    doc = EditDocument.from_polygon(BAR, size=(460, 320))
    doc.apply(Rotation(60, 120, 20, 120, 10))
    doc.apply(Bend(*J, *E, 45.0, k=9))
    assert len(doc.steps) == 2 and len(doc.operations) == 2
    path = tmp_path / "s.json"
    doc.save_session(path)
    ops = json.loads(path.read_text())["operations"]
    assert "kind" not in ops[0]  # rotations keep the old format
    assert ops[1] == {"kind": "bend", "x": J[0], "y": J[1], "ex": E[0], "ey": E[1], "angle": 45.0, "k": 9}
    again = EditDocument.load_session(path)
    assert again.operations == doc.operations
    assert shapely.equals_exact(again.figure, doc.figure, 1e-9)


@pytest.mark.parametrize(
    ("op", "words"),
    [({"kind": "twist", "x": 1}, "unknown kind"), ({"kind": "bend", "x": 1, "y": 2}, "broken"),
     ({"kind": "bend", "x": 1, "y": 2, "ex": 3, "ey": 4, "angle": 500}, "at most 360"),
     ({"kind": "bend", "x": 1, "y": 2, "ex": 3, "ey": 4, "angle": 5, "k": 2.5}, "whole number"),
     ({"kind": "reach", "x1": 1, "y1": 2, "x2": 3, "y2": 4, "tx": 5, "ty": "6"}, "non-numeric")],
)
def test_broken_chained_session_entries_are_refused_in_one_line(tmp_path, op, words):
    doc = EditDocument.from_polygon(BAR, size=(460, 320))
    path = tmp_path / "s.json"
    doc.save_session(path)
    data = json.loads(path.read_text())
    data["operations"] = [op]
    path.write_text(json.dumps(data))
    with pytest.raises(SessionError, match=words) as info:
        EditDocument.load_session(path)
    assert "\n" not in str(info.value) and "operation 1" in str(info.value)


def test_refusals(bar, tmp_path):
    _, sk = bar
    with pytest.raises(DeformationError, match="not on the part beyond"):
        cut_bend(sk, *J, *J)  # the end point is the joint itself
    joint = cut_bend(sk, *J, *E).joint
    other = next(s for s in sk.sides(joint.point) if s != joint.side)
    with pytest.raises(DeformationError, match="not on the part beyond"):
        snap_end(sk, Joint(joint.point, other), *E)
    with pytest.raises(MedialEditError, match="no skeleton near the end point"):
        cut_bend(sk, *J, 320.0, 300.0)
    with pytest.raises(DeformationError, match="at most 360"):
        Bend(*J, *E, 400.0)
    with pytest.raises(DeformationError, match="whole number"):
        Bend(*J, *E, 40.0, k=0)
    holed = shapely.Polygon(
        [(20, 80), (420, 80), (420, 160), (20, 160)], [[(200, 110), (240, 110), (240, 130), (200, 130)]]
    )
    sk_holed = build_skeleton(holed)
    with pytest.raises(DeformationError, match="crosses a loop"):
        cut_bend(sk_holed, 100, 120, 350, 120)
    with pytest.raises(DeformationError, match="loop"):
        cut_bend(sk_holed, 220, 95, 350, 120)  # the joint itself on the loop around the hole
    doc = EditDocument.from_polygon(BAR, size=(460, 320))
    with pytest.raises(DeformationError):
        doc.apply(Bend(*J, *J, 30.0))
    assert not doc.steps


def _turns(ring) -> tuple[np.ndarray, np.ndarray]:
    """Each vertex of a ring and the turn (degrees) between the outline segments meeting there."""
    p = np.asarray(ring.coords)[:-1]
    a = np.roll(p, -1, axis=0) - p
    b = np.roll(a, -1, axis=0)
    turn = np.degrees(np.arctan2(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0], (a * b).sum(axis=1)))
    return np.roll(p, -1, axis=0), np.abs(turn)


@pytest.fixture(scope="module")
def lizard_doc():
    return EditDocument.from_image(ROOT / "examples" / "lizard.png")


def test_lizard_tail_curls_without_a_notch(lizard_doc):
    """The issue's kink: one rotation of the tail leaves a corner of its angle; a 120 degree bend keeps every turn
    between successive outline segments under 20 degrees along the curl (the tip beyond E excluded)."""
    single = lizard_doc.snapshot()
    single.apply(Rotation(170, 210, 99, 213, 25))
    v, turn = _turns(single.figure.exterior)
    assert turn[np.hypot(*(v - (170, 210)).T) < 30].max() >= 20.0  # the check sees the notch of a rotation
    doc = lizard_doc.snapshot()
    cut = begin_bend(doc, 170, 210, 45, 285, bend_links(120))
    doc.apply(Bend(170, 210, 45, 285, 120, k=cut.k))
    pose = doc.steps[-1].cut
    frames = pose.chain.frames(pose.angles)
    curl = shapely.LineString([m @ c + t for (m, t), c in zip(frames[:-1], pose.chain.centres, strict=True)])
    v, turn = _turns(doc.figure.exterior)
    near = shapely.distance(shapely.points(v), curl) <= pose.chain.radii.max() + 2
    assert near.sum() > 50
    assert turn[near].max() < 20.0


def test_texture_follows_the_curl(tmp_path):
    """Every pixel of the bent bar shows the source pixel the analytic curl maps it from (a texture that encodes
    its own source coordinates), within a pixel or two, and the bar's old place shows the background."""
    h, w = 320, 460
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.full((h, w, 3), 245, np.uint8)
    inside = (xx >= 20) & (xx <= 420) & (yy >= 100) & (yy <= 140)
    img[..., 0] = np.where(inside, np.clip((xx - 20) * 200 / 400, 0, 200), 245).astype(np.uint8)
    img[..., 1] = np.where(inside, np.clip((yy - 100) * 200 / 40, 0, 200), 245).astype(np.uint8)
    img[..., 2] = np.where(inside, 0, 245).astype(np.uint8)
    Image.fromarray(img).save(tmp_path / "bar.png")
    doc = EditDocument.from_image(tmp_path / "bar.png")
    assert doc.figure.bounds == (20.0, 100.0, 420.0, 140.0)
    doc.apply(Bend(*J, *E, A))
    out = render(doc).astype(float)
    big_r = S / math.radians(A)
    c = np.array([J[0], J[1] - big_r])
    rel_x, rel_y = xx - c[0], yy - c[1]
    rho, theta = np.hypot(rel_x, rel_y), np.arctan2(rel_x, rel_y)
    sector = (np.abs(rho - big_r) <= 16) & (theta > 0.05) & (theta < math.radians(A) - 0.05)
    src_x, src_y = J[0] + big_r * theta[sector], J[1] + (rho[sector] - big_r)
    got_x = out[..., 0][sector] * 400 / 200 + 20
    got_y = out[..., 1][sector] * 40 / 200 + 100
    err = np.hypot(got_x - src_x, got_y - src_y)
    assert sector.sum() > 5000
    assert np.median(err) < 1.5 and np.percentile(err, 95) < 3.0, (np.median(err), np.percentile(err, 95))
    old = (xx >= 272) & (xx <= 416) & (yy >= 102) & (yy <= 138)  # where the bar was, now empty
    assert np.all(np.abs(out[old][:, :3] - 245) <= 12)
