import json

import numpy as np
import shapely

from medialedit.core.medial import build_skeleton, prune
from medialedit.core.output import figure_json, skeleton_json


def test_figure_block_counts_rings_and_pixels():
    fig = shapely.Polygon([[0, 0], [10, 0], [10, 8], [0, 8]], [[[2, 2], [2, 4], [4, 4], [4, 2]]])
    doc = figure_json(fig, dropped_pixels=3, filled_pixels=0)
    assert doc["components"] == 1 and doc["holes"] == 1
    assert doc["area"] == 76 and doc["perimeter"] == 36 + 8
    assert [len(r) for r in doc["rings"]] == [4, 4] and doc["dropped_pixels"] == 3
    assert all(isinstance(v, int) for ring in doc["rings"] for xy in ring for v in xy)
    json.dumps(doc)


def test_skeleton_block_runs_each_edge_from_u_to_v_and_counts_degrees_over_chosen_edges():
    sk = build_skeleton(shapely.box(0, 0, 40, 10))
    for keep in (None, prune(sk, 1.5)):
        doc = skeleton_json(sk, keep)
        nodes = doc["nodes"]
        degree = np.zeros(len(nodes), int)
        for e in doc["edges"]:
            pts = np.asarray(e["points"])
            u, v = nodes[e["u"]], nodes[e["v"]]
            np.testing.assert_allclose(pts[0], [u["x"], u["y"], u["r"]])
            np.testing.assert_allclose(pts[-1], [v["x"], v["y"], v["r"]])
            degree[[e["u"], e["v"]]] += 1
        assert [n["degree"] for n in nodes] == degree.tolist()
    # The rectangle's textbook skeleton: a middle segment and four corner branches. Cutting a corner branch
    # moves the union of circles by 5 sqrt(2) - 5 = 2.07 px: kept at eps 1.5, pruned at eps 2.5.
    assert len(skeleton_json(sk)["edges"]) == 5
    assert len(skeleton_json(sk, prune(sk, 1.5))["edges"]) == 5
    middle = skeleton_json(sk, prune(sk, 2.5))
    assert len(middle["edges"]) == 1 and [n["degree"] for n in middle["nodes"]] == [1, 1]
