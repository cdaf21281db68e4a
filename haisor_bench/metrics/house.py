"""The metrics of a house (docs/metrics.md, Houses): can a person get from the front door to
every bed, sofa, desk, wardrobe and dresser, and to every drawer and door, and open them?

- **Entrance reach** (``house_entrance_reach``): the share of the house's functional fronts
  walkable from the entrance on the rooms' free-space grids joined across the doors
  (``geometry.house``).
- **Rooms reachable** (``rooms_reachable``): the share of rooms a person from the entrance
  can step into.
- **Blocked doors** (``house_blocked_doors``): the house's doors whose clearance box holds
  a part on either side (``geometry.openings``).
- **Walkable area** (``house_walkable_area``): the m² walkable from the entrance.
- And over the rooms: collisions summed (``house_collision``), the mean p of every movable
  part (``house_movable_manipulation``), the mean accuracy of the furnished rooms
  (``house_accuracy``); per room, the paper's four metrics (``rooms``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from haisor_bench.assets import AssetLibrary
from haisor_bench.geometry import ADULT, Body, FreeSpaceSampling, SceneGeometry
from haisor_bench.geometry.house import HouseReach, house_reach
from haisor_bench.metrics import Fidelity, Rationality, compute_metrics
from haisor_bench.metrics.registry import Metric
from haisor_bench.registry import Registry
from haisor_bench.scene.house import HALL, House
from haisor_bench.sim.config import PhysicsConfig, TrialConfig

ROOM_METRICS = ("collision", "n_wall", "n_obj", "free_space", "movable_manipulation", "n_movable", "accuracy",
                "doors_blocked")
"""What ``rooms`` gives for every room."""


@dataclass(frozen=True)
class HouseInputs:
    house: House
    reach: HouseReach
    rooms: list[dict[str, Any]]
    """Per room, ``compute_metrics`` of its scene (``House.room_scene``)."""
    cell_areas: dict[str, float]


def _blocked_doors(x: HouseInputs) -> int:
    blocked = {o["id"] for room in x.rooms for o in room["openings"] if o["kind"] == "door" and o["blocked"]}
    return sum(door.id in blocked for door in x.house.doors)


def _manipulation(x: HouseInputs) -> float | None:
    ps = [p["p"] for room in x.rooms for p in room["parts"]]
    return float(np.mean(ps)) if ps else None


def _accuracy(x: HouseInputs) -> float | None:
    scores = [room["accuracy"] for room in x.rooms if room["accuracy"] is not None]
    return float(np.mean(scores)) if scores else None


def _walkable_area(x: HouseInputs) -> float:
    return float(sum(w.sum(axis=(1, 2)).mean() * x.cell_areas[r] for r, w in x.reach.walkable.items()))


HOUSE_METRICS: Registry[Metric] = Registry("house metric")
for _metric in (
    Metric("house_entrance_reach", "Entrance reach", lambda x: x.reach.entrance_reach, "higher", column=True),
    Metric("rooms_reachable", "Rooms reachable", lambda x: float(np.mean(list(x.reach.rooms_reached.values()))),
           "higher", column=True),
    Metric("house_blocked_doors", "Blocked doors", _blocked_doors, "lower", digits=2, column=True),
    Metric("house_walkable_area", "Walkable area", _walkable_area, "higher", digits=1, unit="m²", column=True),
    Metric("house_collision", "Collision", lambda x: sum(room["collision"] for room in x.rooms), "lower",
           column=True),
    Metric("house_movable_manipulation", "Movable Manipulation", _manipulation, "higher", column=True),
    Metric("house_accuracy", "Accuracy", _accuracy, "higher", digits=1, unit="%", column=True),
    Metric("n_rooms", "Rooms", lambda x: len(x.house.rooms), digits=0),
    Metric("n_doors", "Doors", lambda x: len(x.house.doors), digits=0),
    Metric("n_fronts", "Functional fronts", lambda x: len(x.reach.fronts), digits=0),
):
    HOUSE_METRICS.add(_metric.name, _metric, _metric.title)


def compute_house_metrics(house: House, manip: Fidelity = "kinematic",
                          free_space_sampling: FreeSpaceSampling = "random",
                          library: AssetLibrary | None = None, accuracy: bool = True,
                          rationality: Rationality | None = None, physics: PhysicsConfig = PhysicsConfig(),
                          trial: TrialConfig = TrialConfig(), body: Body = ADULT,
                          room_metrics: dict[str, dict] | None = None) -> dict[str, Any]:
    """Every house metric of ``HOUSE_METRICS``, ``rooms``: per room its id, type, the
    ``ROOM_METRICS`` and the share of draws a person from the entrance steps in, and
    ``fronts``: per functional front its room, object, part and reached share. The
    arguments are ``compute_metrics``'s; halls get no accuracy (no regressor scores them).
    ``room_metrics``: ``compute_metrics`` of rooms (``House.room_scene``) computed already,
    by room id."""
    library = library or AssetLibrary.bundled()
    rationality = (rationality or Rationality("B")) if accuracy else None
    known = room_metrics or {}
    per_room, geometries = [], {}
    for room in house.rooms:
        scene = house.room_scene(room.id)
        scored = accuracy and room.room_type != HALL
        per_room.append(known[room.id] if room.id in known else compute_metrics(
            scene, manip, free_space_sampling, library, scored, rationality if scored else None, physics, trial,
            body=body))
        geometries[room.id] = SceneGeometry.from_scene(scene, library.parts, free_space_sampling, body=body)
    reach = house_reach(house, geometries)
    inputs = HouseInputs(house, reach, per_room, {r: g.grid.cell_area for r, g in geometries.items()})
    out: dict[str, Any] = {m.name: m.compute(inputs) for m in HOUSE_METRICS.entries()}
    out["rooms"] = [{"room": room.id, "room_type": room.room_type, **{k: values[k] for k in ROOM_METRICS},
                     "reached": reach.rooms_reached[room.id]} for room, values in zip(house.rooms, per_room)]
    out["fronts"] = [{"room": f.room, "object": f.object, "part": f.part, "reached": f.reached} for f in reach.fronts]
    return out
