"""An asset library: a folder of PartNet-Mobility-format models (the bundled library by
default, or the real data set), with our category for each and cached loading."""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache, cached_property
from pathlib import Path

from haisor_bench.assets.mesh import Mesh
from haisor_bench.assets.partnet import AssetModel, load_partnet_model, mesh_frames, read_json, read_model_files
from haisor_bench.assets.urdf import Transform, Urdf
from haisor_bench.errors import AssetError
from haisor_bench.paths import bundled_library_dir, library_model_ids
from haisor_bench.scene.categories import CATEGORY_INDEX
from haisor_bench.scene.model import Object, Part, box_part


@dataclass(frozen=True)
class ModelInfo:
    """What the library knows of a model without reading its meshes."""

    id: str
    category: str | None
    model_cat: str
    n_hinges: int
    n_sliders: int


@dataclass(frozen=True)
class ModelGeometry:
    """A model's files as physics builds it: the URDF, every link's frame at rest and its
    visual meshes (mesh frame)."""

    urdf: Urdf
    frames: dict[str, Transform]
    meshes: dict[str, list[Mesh]]


class AssetLibrary:
    """Models of one folder, each loaded once.

    Args:
        directory: a folder with one sub-folder per model; defaults to the bundled library.
        warn: told, one line each, of model folders left out (once, when the folder is
            first listed) and of what was assumed about a model's files (when it loads);
            by default printed to standard error.
    """

    def __init__(self, directory: str | Path | None = None, warn: Callable[[str], None] | None = None):
        self.directory = Path(directory) if directory is not None else bundled_library_dir()
        if not self.directory.is_dir():
            raise AssetError(f"{self.directory}: asset library folder does not exist")
        self.warn = warn or _print_warning
        self._models: dict[str, AssetModel] = {}
        self._parts: dict[tuple, tuple[Part, ...]] = {}
        self._geometry: dict[str, ModelGeometry] = {}

    @staticmethod
    def bundled() -> AssetLibrary:
        """The bundled library, one instance per process: what every function given no
        library uses, so that models load once however often it is called."""
        return _bundled()

    @cached_property
    def _scan(self) -> tuple[dict[str, ModelInfo], dict[str, str]]:
        infos, broken = {}, {}
        for model_id in sorted(library_model_ids(self.directory)):
            try:
                info = read_model_info(self.directory / model_id)
            except AssetError as exc:
                broken[model_id] = str(exc)
                continue
            if info.category is not None:
                infos[model_id] = info
        if broken:
            first = next(iter(broken.values()))
            self.warn(f"{self.directory}: {len(broken)} model folder{'s' * (len(broken) > 1)} cannot be read and "
                      f"{'are' if len(broken) > 1 else 'is'} left out (first: {first}); "
                      f"`assets list --assets {self.directory}` names every one")
        return infos, broken

    @property
    def infos(self) -> dict[str, ModelInfo]:
        """Every model with a floor-furniture category, by id (models whose files cannot be
        read are left out: ``broken``)."""
        return self._scan[0]

    @property
    def broken(self) -> dict[str, str]:
        """Model folders left out of the library, with the reason (one line each)."""
        return self._scan[1]

    @property
    def ids(self) -> frozenset[str]:
        return frozenset(self.infos)

    def ids_of(self, category: str) -> list[str]:
        return [i for i, info in self.infos.items() if info.category == category]

    def model(self, model_id: str) -> AssetModel:
        if model_id not in self._models:
            if model_id not in self.infos:
                if model_id in self.broken:
                    raise AssetError(self.broken[model_id])
                raise AssetError(f"{self.directory}: no furniture model {model_id!r}")
            info = self.infos[model_id]
            urdf, meshes = files = read_model_files(self.directory / model_id)
            model = load_partnet_model(self.directory / model_id, info.category, files)
            for line in model.warnings:
                self.warn(line)
            self._models[model_id] = model
            self._geometry[model_id] = ModelGeometry(urdf, mesh_frames(urdf), meshes)
        return self._models[model_id]

    def geometry(self, model_id: str) -> ModelGeometry:
        """The model's URDF and meshes, read with the model (every room's physics world
        rebuilds its furniture from them)."""
        self.model(model_id)
        return self._geometry[model_id]

    def parts(self, obj: Object) -> tuple[Part, ...]:
        """The parts of a scene object in its own frame: its model stretched to its size,
        or one box."""
        key = (obj.asset, tuple(round(v, 9) for v in obj.size))
        if key not in self._parts:
            if obj.asset is None:
                self._parts[key] = (box_part(obj.size),)
            else:
                self._parts[key] = self.model(obj.asset).scaled(obj.size)
        return self._parts[key]


def _print_warning(line: str) -> None:
    print(f"warning: {line}", file=sys.stderr)


@cache
def _bundled() -> AssetLibrary:
    return AssetLibrary()


def read_model_info(model_dir: Path) -> ModelInfo:
    """Category and joint counts of a model from its JSON files.

    Our own models name their category in ``meta.json`` (``haisor_category``); for models
    of the real data set it follows from ``model_cat``, the proportions of
    ``bounding_box.json`` and the movable parts (``partnet_category``).
    """
    if not (model_dir / "meta.json").is_file():
        raise AssetError(f"{model_dir / 'meta.json'}: missing, so the model's category is unknown")
    meta = read_json(model_dir / "meta.json", default={})
    entries = read_json(model_dir / "mobility_v2.json", default=[])
    joints = [e.get("joint") for e in entries if isinstance(e, dict)]
    hinges = sum(j == "hinge" for j in joints)
    sliders = sum(j in ("slider", "slider+") for j in joints)
    model_cat = str(meta.get("model_cat", ""))
    category = meta.get("haisor_category")
    if category is not None and category not in CATEGORY_INDEX:
        raise AssetError(f"{model_dir / 'meta.json'}: unknown haisor_category {category!r}")
    if category is None:
        box = read_json(model_dir / "bounding_box.json", default={})
        if isinstance(box, dict) and "min" in box and "max" in box:
            try:
                size = [float(hi) - float(lo) for lo, hi in zip(box["min"], box["max"], strict=True)]
            except (TypeError, ValueError):
                raise AssetError(f"{model_dir / 'bounding_box.json'}: min and max must be three numbers each") from None
            category = partnet_category(model_cat, size, hinges, sliders)
    return ModelInfo(model_dir.name, category, model_cat, hinges, sliders)


def partnet_category(model_cat: str, size, hinges: int, sliders: int) -> str | None:
    """Our category for a real PartNet-Mobility model. Its meshes are normalised, so only
    proportions (x width, y height, z depth in the mesh frame) and parts can decide."""
    w, h, d = (max(float(v), 1e-6) for v in size)
    wide = max(w, d)
    if model_cat == "StorageFurniture":
        if hinges + sliders == 0:
            return "bookshelf" if h >= 1.2 * wide else "shelf"
        if h >= 1.5 * wide:
            return "wardrobe"
        if wide >= 2.2 * h:
            return "tv_stand"
        if hinges == 0:
            return "dresser" if wide >= 1.3 * h else "nightstand"
        return "cabinet"
    if model_cat == "Table":
        if h <= 0.5 * wide:
            return "coffee_table"
        if wide <= 1.25 * min(w, d) and h >= 0.8 * wide:
            return "side_table"
        return "desk" if sliders else "dining_table"
    if model_cat in ("Chair", "FoldingChair"):
        return "chair"
    if model_cat == "Lamp" and h >= 2.0 * wide:
        return "floor_lamp"
    return None
