"""Furnishing boxes with models (paper §7.1): rank a category's models by the Chamfer
distance between the box's surface and the model's, and pick one of the best ten."""

from __future__ import annotations

import zlib
from collections import OrderedDict

import numpy as np
from scipy.spatial import cKDTree

from haisor_bench.assets.library import AssetLibrary
from haisor_bench.assets.mesh import Mesh, box_mesh
from haisor_bench.assets.partnet import AssetModel, canonical_mesh

TOP_K = 10  # paper §7.1
SURFACE_SAMPLES = 1024
RANK_CACHE = 4096  # boxes whose rankings are kept


class Retriever:
    """Ranks a library's models against boxes. Surface samples are computed once per
    model, with a seed derived from its id, so rankings never depend on call order.

    The model is scaled uniformly to the box's volume (geometric mean of the axis ratios)
    and centred on it before comparing: the distance then measures how well the model's
    shape and proportions fill the box. The chosen model is later stretched to the box
    exactly when the object's parts are built.
    """

    def __init__(self, library: AssetLibrary, top_k: int = TOP_K, samples: int = SURFACE_SAMPLES):
        self.library = library
        self.top_k = top_k
        self.samples = samples
        self._surfaces: dict[str, np.ndarray] = {}
        self._ranks: OrderedDict[tuple, list[tuple[str, float]]] = OrderedDict()

    def rank(self, category: str, size) -> list[tuple[str, float]]:
        """(model id, Chamfer distance) of every model of ``category``, best first."""
        key = (category, *map(float, size))
        if key in self._ranks:  # placement retries ask again for the same box
            self._ranks.move_to_end(key)
            return self._ranks[key]
        ranked = self._rank(category, np.asarray(size, float))
        self._ranks[key] = ranked
        if len(self._ranks) > RANK_CACHE:
            self._ranks.popitem(last=False)
        return ranked

    def _rank(self, category: str, size: np.ndarray) -> list[tuple[str, float]]:
        box = sample_surface(box_mesh(-size / 2, size / 2), self.samples, _seed("box"))
        box_tree = cKDTree(box)
        scored = []
        for model_id in self.library.ids_of(category):
            model = self.library.model(model_id)
            model_size = np.asarray(model.size)
            scale = np.cbrt(np.prod(size) / np.prod(model_size))
            points = (self.surface(model) - [0.0, model_size[1] / 2, 0.0]) * scale
            d_box = box_tree.query(points)[0].mean()
            d_model = cKDTree(points).query(box)[0].mean()
            scored.append((model_id, float(d_box + d_model)))
        return sorted(scored, key=lambda item: (item[1], item[0]))

    def pick(self, category: str, size, rng: np.random.Generator) -> str | None:
        """A random model among the ``top_k`` best for the box, or None when the library
        has no model of the category."""
        ranked = self.rank(category, size)[: self.top_k]
        if not ranked:
            return None
        return ranked[int(rng.integers(len(ranked)))][0]

    def surface(self, model: AssetModel) -> np.ndarray:
        """Surface samples of a model in its canonical frame, closed state."""
        if model.id not in self._surfaces:
            self._surfaces[model.id] = sample_surface(canonical_mesh(model), self.samples,
                                                      _seed(model.id))
        return self._surfaces[model.id]


def sample_surface(mesh: Mesh, n: int, seed: int) -> np.ndarray:
    """``n`` points uniformly distributed over the mesh surface."""
    rng = np.random.default_rng(seed)
    area = mesh.surface_area()
    tri = rng.choice(len(area), size=n, p=area / area.sum())
    u, v = rng.random(n), rng.random(n)
    flip = u + v > 1
    u[flip], v[flip] = 1 - u[flip], 1 - v[flip]
    a, b, c = (mesh.vertices[mesh.faces[tri, k]] for k in range(3))
    return a + u[:, None] * (b - a) + v[:, None] * (c - a)


def _seed(name: str) -> int:
    return zlib.crc32(name.encode())
