"""Scene data model and the ``haisor-scene/1`` file format."""

from haisor_bench.scene.categories import CATEGORIES, CATEGORY_INDEX, ROOM_TYPES, RoomType, category_from_label
from haisor_bench.scene.io import FORMAT, load_scene, save_scene, scene_from_dict, scene_text, scene_to_dict
from haisor_bench.scene.model import Joint, JointType, Object, Opening, Part, Room, Scene, box_part

__all__ = [
    "CATEGORIES", "CATEGORY_INDEX", "FORMAT", "ROOM_TYPES", "Joint", "JointType", "Object", "Opening", "Part", "Room",
    "RoomType", "Scene", "box_part", "category_from_label", "load_scene", "save_scene", "scene_from_dict",
    "scene_text", "scene_to_dict",
]
