"""The Sync2Gen-Opt agent (paper §7.2 (3)): L-BFGS on a MAP objective over the object
translations, walked to with legal moves."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from matplotlib.path import Path as PolygonPath
from torch.nn import functional as F

from haisor_bench.agents.target import TargetLayoutAgent
from haisor_bench.errors import InputError
from haisor_bench.exact import sin_cos
from haisor_bench.generators.learned import encode_scene
from haisor_bench.generators.sync2gen import Sync2GenGenerator, Sync2GenTrainConfig
from haisor_bench.raster.channels import WINDOW_HALF_EXTENT

HUMAN_PASSAGE = 0.6  # m: a gap narrower than this lets nobody through; wider ones are free space


class Sync2GenOptAgent(TargetLayoutAgent):
    """Sync2Gen's optimisation step with the prior the paper gives it for this comparison.

    The layout's translations t (existence and everything else fixed: nothing is added or
    removed) and the VAE's latent code z minimise, with L-BFGS from the scene and from the
    encoder's mean,

    .. math::
        E(t, z) = w_p\\,\\underbrace{w_e\\,\\mathrm{BCE}(e, \\hat e(z)) + w_a \\sum_s e_s \\lVert a_s(t) - \\hat a_s(z)\\rVert^2
        + \\tfrac12 \\lVert z\\rVert^2}_{-\\log p(t \\mid z)\\,p(z)\\ \\text{(the shipped Sync2Gen VAE)}}
        + w_c \\sum_{i<j} A_{ij}(t) + w_w \\sum_{i, k} o_{ik}(t)^2 + w_f \\sum_{i<j} g_{ij}(t)\\,(c - g_{ij}(t))_+

    with the VAE's own weights w_e, w_a (its training objective), scaled by w_p, on the slot vector of the
    scene (e existence, a attributes), A_ij the overlap of the footprints of two objects at
    heights that meet, o_ik how far corner k of object i's footprint lies outside the floor,
    and g_ij the gap between two footprints, penalised where it is narrower than a person's
    passage c = 0.6 m (close it or open it: free space). The result is reached with the
    moves every agent has (``moves_toward``). It optimises continuously: the moves only
    follow.

    Args:
        prior_weight: w_p, the prior's share against the added terms (how 0.1 and w_f = 10
            were chosen: ``docs/results.md``, "The baselines' settings").
        collision_weight: w_c, per m² of overlap.
        wall_weight: w_w, per m² of squared distance outside the floor.
        free_space_weight: w_f, per m² of the narrow-gap term.
        iterations: L-BFGS iterations at most.
        checkpoint: a Sync2Gen checkpoint, or a folder of ``sync2gen-ROOM.pt`` files
            (default: the shipped ones).
    """

    name = "sync2gen-opt"
    report_note = ("optimises continuously (L-BFGS over the object translations, paper §7.2); its "
                   "0.1 m moves then walk to the optimised layout within the step budget")

    def __init__(self, prior_weight: float = 0.1, collision_weight: float = 100.0, wall_weight: float = 100.0,
                 free_space_weight: float = 10.0, iterations: int = 100, checkpoint: Path | None = None):
        if min(prior_weight, collision_weight, wall_weight, free_space_weight) < 0 or iterations < 1:
            raise InputError("agent 'sync2gen-opt': the weights must be ≥ 0 and iterations ≥ 1")
        self.prior_weight = prior_weight
        self.weights = (collision_weight, wall_weight, free_space_weight)
        self.iterations = iterations
        self.checkpoint = checkpoint
        self._generator: Sync2GenGenerator | None = None

    def setup(self, rooms: tuple[str, ...]) -> None:
        """Load the Sync2Gen VAE of every room type before the first scene."""
        self._generator = Sync2GenGenerator(checkpoints=self.checkpoint)
        for room in rooms:
            self._generator.network(room)

    def checkpoints(self, rooms: tuple[str, ...]) -> list:
        """The VAE checkpoints it loads, whose hashes a run records."""
        return Sync2GenGenerator(checkpoints=self.checkpoint).checkpoint_files(rooms)

    def target_layout(self, env, rng: np.random.Generator) -> np.ndarray:
        return self.optimise(env)[0]

    def optimise(self, env) -> tuple[np.ndarray, float, float]:
        """The optimised (x, z) of every object (the scene's own where L-BFGS diverges), and
        the objective E before and after."""
        if self._generator is None:
            self._generator = Sync2GenGenerator(env.library, self.checkpoint)
        net = self._generator.network(env.room)
        layout = env.geometry.layout
        room = encode_scene(env.scene)
        slots, slot_of = _slots(net.layout, room)
        slots = torch.from_numpy(slots)
        floor = net.floor.inputs([room.floor], room.room_type)
        with torch.no_grad():
            z0 = net.encode(slots[None], floor)[0][0]
        objects = np.flatnonzero(slot_of >= 0)
        rows, objects = torch.from_numpy(slot_of[objects]), torch.from_numpy(objects)
        center, half = torch.from_numpy(room.center), WINDOW_HALF_EXTENT[room.room_type]
        start = layout.obj_pos[:, [0, 2]].copy()
        t = torch.tensor(start, requires_grad=True)
        z = z0.clone().requires_grad_(True)
        terms = _LayoutTerms(layout, *self.weights)
        vae = Sync2GenTrainConfig()
        optimiser = torch.optim.LBFGS([t, z], max_iter=self.iterations, line_search_fn="strong_wolfe")

        def objective():
            decoded = net.decode(z[None], floor)[0]
            current = slots.clone()
            current[rows, 1:3] = ((t[objects] - center) / half).float()
            exists = current[:, 0]
            prior = vae.existence_weight * F.binary_cross_entropy_with_logits(decoded[:, 0], exists, reduction="sum") \
                + vae.attribute_weight * ((decoded[:, 1:] - current[:, 1:]) ** 2).sum(-1).mul(exists).sum() \
                + 0.5 * (z ** 2).sum()
            return self.prior_weight * prior.double() + terms(t)

        def closure():
            optimiser.zero_grad()
            energy = objective()
            energy.backward()
            return energy

        before = float(optimiser.step(closure).detach())  # L-BFGS returns E at its first evaluation
        out = t.detach().numpy()
        if not np.all(np.isfinite(out)):
            return start, before, before
        with torch.no_grad():
            return out, before, float(objective())


def _slots(slot_layout, room) -> tuple[np.ndarray, np.ndarray]:
    """The room's slot vector and the slot of every object (−1 for those beyond their
    category's slots), assigned as ``SlotLayout.vectorize`` orders them (x, then z)."""
    slots = slot_layout.vectorize(room)
    slot_of = np.full(len(room.categories), -1, dtype=np.int64)
    for c, k in enumerate(slot_layout.counts):
        members = np.flatnonzero(room.categories == c)
        members = members[np.lexsort((room.boxes[members, 1], room.boxes[members, 0]))][:k]
        slot_of[members] = slot_layout.start[c] + np.arange(len(members))
    return slots, slot_of


class _LayoutTerms:
    """The collision, wall and free-space terms of ``Sync2GenOptAgent`` on object footprints
    (axis-aligned boxes of the turned objects), differentiable in the translations."""

    def __init__(self, layout, collision_weight: float, wall_weight: float, free_space_weight: float):
        size = layout.obj_size
        s, c = (np.abs(v) for v in sin_cos(layout.obj_yaw))
        self.half = torch.from_numpy(np.column_stack([c * size[:, 0] + s * size[:, 2],
                                                      s * size[:, 0] + c * size[:, 2]]) / 2)
        bottom, top = layout.obj_pos[:, 1], layout.obj_pos[:, 1] + size[:, 1]
        meet = (bottom[:, None] < top[None, :]) & (bottom[None, :] < top[:, None])
        self.pairs = torch.from_numpy(np.argwhere(np.triu(meet, 1)))
        self.polygon = PolygonPath(layout.floor)
        self.edges = torch.from_numpy(np.stack([layout.floor, np.roll(layout.floor, -1, axis=0)], axis=1))
        self.weights = collision_weight, wall_weight, free_space_weight

    def __call__(self, t: torch.Tensor) -> torch.Tensor:
        w_c, w_w, w_f = self.weights
        lo, hi = t - self.half, t + self.half
        energy = t.new_zeros(())
        if len(self.pairs):
            i, j = self.pairs[:, 0], self.pairs[:, 1]
            overlap = (torch.minimum(hi[i], hi[j]) - torch.maximum(lo[i], lo[j])).clamp(min=0)
            energy = energy + w_c * overlap.prod(dim=1).sum()
            apart = (torch.maximum(lo[i], lo[j]) - torch.minimum(hi[i], hi[j])).clamp(min=0)
            gap = torch.sqrt((apart ** 2).sum(dim=1) + 1e-12) * (apart.sum(dim=1) > 0)
            energy = energy + w_f * (gap * (HUMAN_PASSAGE - gap).clamp(min=0)).sum()
        signs = torch.tensor([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]], dtype=t.dtype)
        corners = (t[:, None, :] + signs[None] * self.half[:, None, :]).reshape(-1, 2)
        outside = torch.from_numpy(~self.polygon.contains_points(corners.detach().numpy()))
        if outside.any():
            energy = energy + w_w * (_distance_to_edges(corners[outside], self.edges) ** 2).sum()
        return energy


def _distance_to_edges(points: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
    """(P,) distance of each point to the nearest of the (E, 2, 2) segments."""
    a, b = edges[:, 0], edges[:, 1]
    ab = b - a
    ap = points[:, None, :] - a[None]
    u = ((ap * ab[None]).sum(-1) / (ab ** 2).sum(-1)[None]).clamp(0, 1)
    nearest = a[None] + u[..., None] * ab[None]
    return torch.sqrt(((points[:, None, :] - nearest) ** 2).sum(-1) + 1e-12).min(dim=1).values
