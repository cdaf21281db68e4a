"""Scene data model and the ``haisor-scene/1`` file format."""

from haisor_bench.scene.categories import CATEGORIES, CATEGORY_INDEX, ROOM_TYPES, category_from_label
from haisor_bench.scene.io import FORMAT, load_scene, save_scene, scene_from_dict, scene_to_dict
from haisor_bench.scene.model import Joint, Object, Part, Room, Scene, box_part

__all__ = [
    "CATEGORIES", "CATEGORY_INDEX", "FORMAT", "ROOM_TYPES", "Joint", "Object", "Part", "Room",
    "Scene", "box_part", "category_from_label", "load_scene", "save_scene", "scene_from_dict",
    "scene_to_dict",
]
