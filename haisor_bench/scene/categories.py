"""The C = 20 object categories and the mapping from 3D-FRONT / ATISS class names."""

from __future__ import annotations

from typing import Literal, get_args

CATEGORIES: tuple[str, ...] = (
    "double_bed", "single_bed", "nightstand", "wardrobe", "dresser", "desk",
    "dressing_table", "chair", "armchair", "stool", "sofa", "coffee_table", "side_table",
    "dining_table", "tv_stand", "bookshelf", "cabinet", "shelf", "floor_lamp", "ottoman",
)
CATEGORY_INDEX: dict[str, int] = {name: i for i, name in enumerate(CATEGORIES)}

RoomType = Literal["bedroom", "livingroom"]
ROOM_TYPES: tuple[str, ...] = get_args(RoomType)

# ATISS's 3D-FRONT class names (bedroom and living-room vocabularies). None marks classes
# that do not stand on the floor and are dropped on import. "table" is ATISS's catch-all
# for tables not otherwise named; in 3D-FRONT bedrooms and living rooms these are mostly
# small occasional tables, so it maps to side_table.
ATISS_TO_CATEGORY: dict[str, str | None] = {
    "armchair": "armchair",
    "bookshelf": "bookshelf",
    "cabinet": "cabinet",
    "ceiling_lamp": None,
    "chair": "chair",
    "chaise_longue_sofa": "sofa",
    "children_cabinet": "cabinet",
    "chinese_chair": "chair",
    "coffee_table": "coffee_table",
    "console_table": "side_table",
    "corner_side_table": "side_table",
    "desk": "desk",
    "dining_chair": "chair",
    "dining_table": "dining_table",
    "double_bed": "double_bed",
    "dressing_chair": "stool",
    "dressing_table": "dressing_table",
    "floor_lamp": "floor_lamp",
    "kids_bed": "single_bed",
    "l_shaped_sofa": "sofa",
    "lazy_sofa": "armchair",
    "lounge_chair": "armchair",
    "loveseat_sofa": "sofa",
    "multi_seat_sofa": "sofa",
    "nightstand": "nightstand",
    "ottoman": "ottoman",
    "pendant_lamp": None,
    "round_end_table": "side_table",
    "shelf": "shelf",
    "single_bed": "single_bed",
    "sofa": "sofa",
    "stool": "stool",
    "table": "side_table",
    "tv_stand": "tv_stand",
    "wardrobe": "wardrobe",
    "wine_cabinet": "cabinet",
}

# 3D-FUTURE ``model_info.json`` "category" strings → ATISS class names (as ATISS's
# dataset preparation maps them).
FUTURE_TO_ATISS: dict[str, str] = {
    "Armchair": "armchair",
    "Bookcase / jewelry Armoire": "bookshelf",
    "Bunk Bed": "kids_bed",
    "Ceiling Lamp": "ceiling_lamp",
    "Chaise Longue Sofa": "chaise_longue_sofa",
    "Children Cabinet": "children_cabinet",
    "Classic Chinese Chair": "chinese_chair",
    "Coffee Table": "coffee_table",
    "Corner/Side Table": "corner_side_table",
    "Desk": "desk",
    "Dining Chair": "dining_chair",
    "Dining Table": "dining_table",
    "Double Bed": "double_bed",
    "Dressing Chair": "dressing_chair",
    "Dressing Table": "dressing_table",
    "Drawer Chest / Corner cabinet": "cabinet",
    "Floor Lamp": "floor_lamp",
    "Footstool / Sofastool / Bed End Stool / Stool": "stool",
    "Kids Bed": "kids_bed",
    "King-size Bed": "double_bed",
    "L-shaped Sofa": "l_shaped_sofa",
    "Lazy Sofa": "lazy_sofa",
    "Lounge Chair / Cafe Chair / Office Chair": "lounge_chair",
    "Lounge Chair / Book-chair / Computer Chair": "lounge_chair",
    "Loveseat Sofa": "loveseat_sofa",
    "Nightstand": "nightstand",
    "Pendant Lamp": "pendant_lamp",
    "Round End Table": "round_end_table",
    "Shelf": "shelf",
    "Sideboard / Side Cabinet / Console Table": "console_table",
    "Sideboard / Side Cabinet / Console": "console_table",
    "Single bed": "single_bed",
    "Three-seat / Multi-seat Sofa": "multi_seat_sofa",
    "Three-Seat / Multi-seat Sofa": "multi_seat_sofa",
    "TV Stand": "tv_stand",
    "Tea Table": "coffee_table",
    "Wardrobe": "wardrobe",
    "Wine Cabinet": "wine_cabinet",
    "Barstool": "stool",
    "Hanging Chair": "armchair",
    "Folding chair": "chair",
    "Bed Frame": "double_bed",
    "Couch Bed": "sofa",
    "U-shaped Sofa": "multi_seat_sofa",
    "Two-seat Sofa": "loveseat_sofa",
}


# AI2-THOR's object types (ProcTHOR's and Holodeck's ``Bed|3|1``, ``Sofa_208_1``) and the
# plain names Holodeck's objects carry (``double bed-0``), lower case without spaces or
# underscores, for what the tables above do not already name. THOR's beds are double beds;
# its small objects, wall hangings and ceiling lights stand on no floor.
THOR_TO_CATEGORY: dict[str, str | None] = {
    "bed": "double_bed",
    "doublebed": "double_bed",
    "singlebed": "single_bed",
    "bunkbed": "single_bed",
    "sidetable": "side_table",
    "endtable": "side_table",
    "coffeetable": "coffee_table",
    "diningtable": "dining_table",
    "tvstand": "tv_stand",
    "shelvingunit": "bookshelf",
    "bookcase": "bookshelf",
    "floorlamp": "floor_lamp",
    "dressingtable": "dressing_table",
    "vanity": "dressing_table",
    "chestofdrawers": "dresser",
    "couch": "sofa",
    "loveseat": "sofa",
    "sectionalsofa": "sofa",
    "officechair": "chair",
    "diningchair": "chair",
    "footstool": "ottoman",
    "pouf": "ottoman",
    "television": None,
    "painting": None,
    "houseplant": None,
    "desklamp": None,
    "ceilinglamp": None,
    "pendantlamp": None,
}

FUTURE_NAME: dict[str, str] = {
    "double_bed": "Double Bed", "single_bed": "Single bed", "nightstand": "Nightstand", "wardrobe": "Wardrobe",
    "desk": "Desk", "dressing_table": "Dressing Table", "chair": "Dining Chair", "armchair": "Armchair",
    "stool": "Footstool / Sofastool / Bed End Stool / Stool", "sofa": "Three-seat / Multi-seat Sofa",
    "coffee_table": "Coffee Table", "side_table": "Corner/Side Table", "dining_table": "Dining Table",
    "tv_stand": "TV Stand", "bookshelf": "Bookcase / jewelry Armoire", "cabinet": "Drawer Chest / Corner cabinet",
    "shelf": "Shelf", "floor_lamp": "Floor Lamp",
}
"""Our category → the 3D-FUTURE ``category`` string that maps back to it (written by the
3D-FRONT export); a category 3D-FUTURE has no name for (dresser, ottoman) keeps its own."""


def future_name(category: str) -> str:
    return FUTURE_NAME.get(category, category)


def category_from_label(label: str) -> str | None:
    """Our category for a class name from 3D-FRONT, ATISS, AI2-THOR (ProcTHOR, Holodeck) or
    our own vocabulary.

    Returns None for classes that are known but not floor furniture (ceiling and pendant
    lamps). Raises KeyError for a name no table knows.
    """
    if label in CATEGORY_INDEX:
        return label
    key = FUTURE_TO_ATISS.get(label, label)
    key = key.strip().lower().replace(" ", "_").replace("-", "_")
    if key in ATISS_TO_CATEGORY:
        return ATISS_TO_CATEGORY[key]
    if key in CATEGORY_INDEX:
        return key
    return THOR_TO_CATEGORY[key.replace("_", "")]
