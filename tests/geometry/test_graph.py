import math

import numpy as np
import pytest
import torch
from torch_geometric.data import Data
from torch_geometric.utils import is_undirected

from haisor_bench.geometry import GraphBuilder, Layout
from haisor_bench.geometry.graph import OBJECT_FEATURES, PART_FEATURES, proximity_edges
from haisor_bench.scene import CATEGORY_INDEX
from tests.conftest import RECT, make_scene


def test_eq1_edges_on_a_four_node_graph():
    p = np.array([[0.0, 0, 0], [1.0, 0, 0], [3.0, 0, 0], [0.0, 0, 0.5]])
    e = np.array([[1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0], [0.2, 0, 0]])
    edges = proximity_edges(p, e)
    pairs = {tuple(x) for x in edges.T}
    # |p0 - p1| = 1 ≤ (1 + 1)/2: linked; 0–2 and 1–2 too far; 0–3: 0.5 ≤ 0.6.
    assert pairs == {(0, 1), (1, 0), (0, 3), (3, 0)}


def test_two_layer_graph(library):
    scene = make_scene(RECT, [("nightstand", "nightstand-01", (1.0, 0.5), 0.0, (0.45, 0.55, 0.456)),
                              ("double_bed", None, (1.9, 1.3), 0.0, (1.6, 1.0, 2.0)),
                              ("chair", "chair-01", (3.6, 2.6), math.pi / 2, (0.45, 0.9, 0.5))])
    layout = Layout(scene, library.parts)
    g = GraphBuilder(layout).build(layout)
    assert g.obj_x.shape == (3, OBJECT_FEATURES)
    # nightstand: body + 2 drawers × 3 states; bed: 1 box; chair: 3 static parts.
    assert g.part_x.shape == (1 + 2 * 3 + 1 + 3, PART_FEATURES)
    assert g.part_owner.tolist() == [0] * 7 + [1] + [2] * 3
    assert g.obj_x[0, 3:6].tolist() == pytest.approx([0.45, 0.55, 0.456])
    assert g.obj_x[0, 10] == 1.0 and g.obj_x[1, 10] == 0.0  # has movable parts
    assert g.obj_x[2, 11 + CATEGORY_INDEX["chair"]] == 1.0
    assert g.obj_x[2, 6:10] == pytest.approx([math.cos(math.pi / 4), 0, math.sin(math.pi / 4), 0])
    assert g.part_x[:7, 10].tolist() == [1.0] * 6 + [0.0]  # two drawers × 3 states, then the body
    # Edge features are p_source − p_target.
    src, dst = g.obj_edge_index
    assert np.allclose(g.obj_edge_attr, g.obj_x[src, :3] - g.obj_x[dst, :3])
    # Part edges only join parts whose objects are linked (or the same object).
    linked = {tuple(x) for x in g.obj_edge_index.T}
    for a, b in g.part_edge_index.T:
        oa, ob = g.part_owner[a], g.part_owner[b]
        assert oa == ob or (oa, ob) in linked
    assert (0, 2) not in linked  # the chair is far from the nightstand
    assert g.wall.shape == (3, 4)
    data = Data(x=torch.from_numpy(g.part_x), edge_index=torch.from_numpy(g.part_edge_index),
                edge_attr=torch.from_numpy(g.part_edge_attr))
    data.validate(raise_on_error=True)
    assert is_undirected(data.edge_index)  # features are p_a − p_b one way, p_b − p_a back


def test_graph_follows_moves(library):
    scene = make_scene(RECT, [("cabinet", None, (1.0, 1.0), 0.0, (1.0, 1.0, 1.0)),
                              ("cabinet", None, (3.0, 1.0), 0.0, (1.0, 1.0, 1.0))])
    layout = Layout(scene, library.parts)
    builder = GraphBuilder(layout)
    assert builder.build(layout).obj_edge_index.shape[1] == 0
    layout.translate(1, -0.8, 0.0)
    g = builder.build(layout)
    assert g.obj_edge_index.shape[1] == 2 and g.obj_x[1, 0] == pytest.approx(2.2)
    assert g.wall[1] == pytest.approx([1.3, 1.7, 1.5, 0.5])  # walls only, not objects


def test_proximity_edges_match_the_dense_definition():
    rng = np.random.default_rng(0)
    for n, k in ((1, 1), (7, 3), (60, 9)):
        p, e = rng.uniform(0, 4, (n, 3)), rng.uniform(0.1, 1.5, (n, 3))
        owner = rng.integers(k, size=n)
        linked = rng.random((k, k)) < 0.5
        linked |= linked.T
        dist = np.linalg.norm(p[:, None] - p[None], axis=-1)
        reach = np.linalg.norm(e, axis=1)
        close = (dist <= (reach[:, None] + reach[None]) / 2) & linked[owner][:, owner]
        np.fill_diagonal(close, False)
        assert np.array_equal(proximity_edges(p, e, owner, linked), np.stack(np.nonzero(close)))
        close = dist <= (reach[:, None] + reach[None]) / 2
        np.fill_diagonal(close, False)
        assert np.array_equal(proximity_edges(p, e), np.stack(np.nonzero(close)))
