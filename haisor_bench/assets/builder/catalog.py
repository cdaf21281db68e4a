"""The bundled furniture library: every model of ``assets/partnet_mobility`` and the
parameters it is built from. Sizes are typical retail furniture sizes."""

from __future__ import annotations

from collections.abc import Callable

from haisor_bench.assets.builder import furniture as F
from haisor_bench.assets.builder.parts import Case, Cell, Row
from haisor_bench.assets.builder.spec import ModelSpec


def _rows(*rows) -> list[Row]:
    """Rows given bottom first as (relative height, "cell cell ...", inner shelves)."""
    out = []
    for row in rows:
        height, cells, *rest = row
        out.append(Row(height, [Cell(kind) for kind in cells.split()], rest[0] if rest else 0))
    return out


def _case(category: str, w, h, d, rows, **kw) -> Callable[[str], ModelSpec]:
    return lambda mid: F.storage(mid, category, Case(w, h, d, _rows(*rows), **kw))


def _pedestal(w, h, d, rows) -> Case:
    return Case(w, h, d, _rows(*rows), base="plinth", base_height=0.05, name="pedestal")


CATALOG: dict[str, Callable[[str], ModelSpec]] = {
    # nightstands
    "nightstand-01": _case("nightstand", 0.45, 0.55, 0.40, [(1, "drawer"), (1, "drawer")], base_height=0.06),
    "nightstand-02": _case("nightstand", 0.50, 0.60, 0.42, [(0.8, "open"), (1, "drawer")],
                           base="legs", base_height=0.14, legs="tapered"),
    "nightstand-03": _case("nightstand", 0.42, 0.62, 0.38, [(1, "drawer"), (1, "drawer"), (1, "drawer")],
                           base_height=0.05),
    "nightstand-04": _case("nightstand", 0.55, 0.52, 0.45, [(1.6, "door_r"), (1, "drawer")],
                           base="legs", base_height=0.12, legs="round"),
    "nightstand-05": _case("nightstand", 0.60, 0.45, 0.40, [(1, "drawer drawer")], base="legs",
                           base_height=0.15, legs="tapered", top_overhang=0.015),
    # dressers
    "dresser-01": _case("dresser", 0.80, 0.85, 0.45, [(1, "drawer")] * 4),
    "dresser-02": _case("dresser", 1.20, 0.80, 0.48, [(1, "drawer drawer")] * 3, base="legs",
                        base_height=0.12, legs="tapered", top_overhang=0.015),
    "dresser-03": _case("dresser", 1.00, 1.05, 0.48, [(1, "drawer")] * 4 + [(0.7, "drawer drawer")]),
    "dresser-04": _case("dresser", 1.50, 0.75, 0.50, [(1, "drawer drawer drawer")] * 3, base_height=0.07),
    # wardrobes
    "wardrobe-01": _case("wardrobe", 1.00, 2.00, 0.58, [(1, "doors", 3)], handle_height=1.05),
    "wardrobe-02": _case("wardrobe", 1.50, 2.10, 0.60, [(1, "door_l doors", 4)], handle_height=1.05),
    "wardrobe-03": _case("wardrobe", 1.20, 2.00, 0.58, [(0.22, "drawer drawer"), (1, "doors", 2)],
                         handle_height=1.1),
    "wardrobe-04": _case("wardrobe", 0.60, 1.90, 0.55, [(1, "door_r", 4)], handle_height=1.0),
    # Two door pairs hinge on both sides of the middle divider; their handles meet at 85°.
    "wardrobe-05": _case("wardrobe", 1.80, 2.20, 0.60, [(1, "doors doors", 3)], handle_height=1.05,
                         door_limit=80.0),
    # cabinets
    "cabinet-01": _case("cabinet", 0.80, 0.90, 0.42, [(1, "doors", 1)]),
    "cabinet-02": _case("cabinet", 1.20, 0.85, 0.45, [(1, "door_l open door_r", 1)], base="legs",
                        base_height=0.15, legs="tapered", top_overhang=0.015),
    "cabinet-03": _case("cabinet", 0.60, 1.10, 0.42, [(2, "doors", 1), (0.5, "drawer")]),
    "cabinet-04": _case("cabinet", 1.00, 0.80, 0.45, [(1, "door_l door_r"), (0.4, "drawer drawer")]),
    # TV stands
    "tv_stand-01": _case("tv_stand", 1.60, 0.45, 0.42, [(1, "door_l open door_r")], base="legs",
                         base_height=0.12, legs="tapered"),
    "tv_stand-02": _case("tv_stand", 1.80, 0.50, 0.45, [(1, "drawer drawer drawer")], base_height=0.06),
    "tv_stand-03": _case("tv_stand", 1.20, 0.55, 0.40, [(0.6, "drawer drawer"), (1, "open")], base="legs",
                         base_height=0.1, legs="round"),
    "tv_stand-04": _case("tv_stand", 2.00, 0.40, 0.45, [(1, "drawer open drawer")], base_height=0.05),
    # book shelves and open shelves
    "bookshelf-01": _case("bookshelf", 0.80, 1.90, 0.32, [(1, "open")] * 5, base_height=0.06),
    "bookshelf-02": _case("bookshelf", 1.00, 2.00, 0.35, [(1.4, "doors", 1)] + [(1, "open")] * 4,
                          base_height=0.06),
    "bookshelf-03": _case("bookshelf", 1.20, 1.80, 0.30, [(1, "open open")] * 5, base="none"),
    "shelf-01": _case("shelf", 0.80, 0.80, 0.38, [(1, "open open")] * 2, base="none"),
    "shelf-02": _case("shelf", 1.20, 1.20, 0.35, [(1, "open open open")] * 3, base="none"),
    "shelf-03": _case("shelf", 1.40, 0.60, 0.40, [(1, "open open open open")], base="legs",
                      base_height=0.12, legs="round"),
    # desks
    "desk-01": lambda m: F.table(m, "desk", 1.00, 0.55, 0.75, apron=0.09, drawers=((0.0, 0.45),)),
    "desk-02": lambda m: F.table(m, "desk", 1.20, 0.60, 0.75, legs="panel",
                                 pedestals=(("right", _pedestal(0.42, 0.72, 0.55, [(1, "drawer")] * 3)),)),
    "desk-03": lambda m: F.table(m, "desk", 1.40, 0.70, 0.76, legs="round", apron=0.07),
    "desk-04": lambda m: F.table(m, "desk", 1.40, 0.65, 0.75, legs="none", pedestals=(
        ("left", _pedestal(0.40, 0.72, 0.60, [(1, "door_l", 1)])),
        ("right", _pedestal(0.40, 0.72, 0.60, [(1, "drawer")] * 2)))),
    # dressing tables
    "dressing_table-01": lambda m: F.table(m, "dressing_table", 1.00, 0.45, 0.75, legs="tapered",
                                           apron=0.10, drawers=((-0.22, 0.34), (0.22, 0.34)),
                                           mirror=(0.60, 0.70)),
    "dressing_table-02": lambda m: F.table(m, "dressing_table", 1.20, 0.50, 0.76, legs="square", pedestals=(
        ("left", _pedestal(0.40, 0.73, 0.45, [(1, "drawer")] * 3)),), mirror=(0.80, 0.80)),
    "dressing_table-03": lambda m: F.table(m, "dressing_table", 0.90, 0.42, 0.74, legs="round",
                                           apron=0.09, drawers=((0.0, 0.40),), mirror=(0.50, 0.90)),
    # coffee, side and dining tables
    "coffee_table-01": lambda m: F.table(m, "coffee_table", 1.10, 0.60, 0.42, leg_size=0.05),
    "coffee_table-02": lambda m: F.table(m, "coffee_table", 1.20, 0.65, 0.40, apron=0.09,
                                         drawers=((0.0, 0.50),), lower_shelf=True),
    "coffee_table-03": lambda m: F.table(m, "coffee_table", 0.90, 0.90, 0.40, top="round", legs="pedestal"),
    "coffee_table-04": lambda m: F.table(m, "coffee_table", 1.00, 1.00, 0.38, legs="round", leg_size=0.06,
                                         lower_shelf=True),
    "side_table-01": lambda m: F.table(m, "side_table", 0.50, 0.50, 0.55, leg_size=0.04),
    "side_table-02": lambda m: F.table(m, "side_table", 0.45, 0.45, 0.60, legs="tapered", leg_size=0.04,
                                       apron=0.10, drawers=((0.0, 0.25),)),
    "side_table-03": lambda m: F.table(m, "side_table", 0.56, 0.56, 0.50, top="round", legs="pedestal"),
    "dining_table-01": lambda m: F.table(m, "dining_table", 1.40, 0.80, 0.75, apron=0.08, leg_size=0.06),
    "dining_table-02": lambda m: F.table(m, "dining_table", 1.80, 0.90, 0.76, legs="tapered", apron=0.08,
                                         leg_size=0.07),
    "dining_table-03": lambda m: F.table(m, "dining_table", 1.10, 1.10, 0.75, top="round", legs="pedestal"),
    "dining_table-04": lambda m: F.table(m, "dining_table", 1.20, 1.20, 0.75, legs="round", apron=0.08,
                                         leg_size=0.06),
    # seating
    "chair-01": lambda m: F.chair(m, 0.45, 0.50, 0.45, 0.90),
    "chair-02": lambda m: F.chair(m, 0.48, 0.52, 0.46, 0.95, legs="round"),
    "chair-03": lambda m: F.chair(m, 0.50, 0.55, 0.47, 0.85, legs="tapered", seat_thickness=0.08,
                                  back_thickness=0.05),
    "chair-04": lambda m: F.chair(m, 0.42, 0.48, 0.44, 0.80),
    "armchair-01": lambda m: F.upholstered(m, "armchair", 0.80, 0.80, 0.85),
    "armchair-02": lambda m: F.upholstered(m, "armchair", 0.90, 0.85, 0.95, arm=0.18, back=0.2),
    "armchair-03": lambda m: F.upholstered(m, "armchair", 0.72, 0.76, 0.80, arm=0.1, arm_height=0.58,
                                           legs=0.16),
    "stool-01": lambda m: F.stool(m, 0.34, 0.45),
    "stool-02": lambda m: F.stool(m, 0.40, 0.45, round_seat=False, cushion=0.1),
    "stool-03": lambda m: F.stool(m, 0.30, 0.65, n_legs=3),
    "sofa-01": lambda m: F.upholstered(m, "sofa", 1.60, 0.88, 0.85, seats=2),
    "sofa-02": lambda m: F.upholstered(m, "sofa", 2.10, 0.92, 0.88, seats=3, arm=0.2),
    "sofa-03": lambda m: F.upholstered(m, "sofa", 2.40, 0.95, 0.78, seats=3, arm=0.14, back=0.22,
                                       seat=0.42, legs=0.06),
    "sofa-04": lambda m: F.upholstered(m, "sofa", 2.50, 0.92, 0.85, seats=3, chaise=0.75),
    "ottoman-01": lambda m: F.ottoman(m, 0.60, 0.45, 0.42),
    "ottoman-02": lambda m: F.ottoman(m, 0.80, 0.50, 0.45, storage=True),
    "ottoman-03": lambda m: F.ottoman(m, 0.50, 0.50, 0.42, round_body=True),
    # beds
    "double_bed-01": lambda m: F.bed(m, "double_bed", 1.60, 2.05, headboard=1.05),
    "double_bed-02": lambda m: F.bed(m, "double_bed", 1.80, 2.10, headboard=1.15, storage_drawers=2),
    "double_bed-03": lambda m: F.bed(m, "double_bed", 1.50, 2.00, headboard=0.90, rail_top=0.32, legs=0.08),
    "single_bed-01": lambda m: F.bed(m, "single_bed", 0.95, 2.00, headboard=0.95),
    "single_bed-02": lambda m: F.bed(m, "single_bed", 1.20, 2.05, headboard=1.0, storage_drawers=2),
    "single_bed-03": lambda m: F.bed(m, "single_bed", 1.00, 2.00, headboard=0.85, rail_top=0.34, legs=0.1),
    # lamps
    "floor_lamp-01": lambda m: F.floor_lamp(m, 1.65),
    "floor_lamp-02": lambda m: F.floor_lamp(m, 1.55, shade="drum", shade_radius=0.22),
    "floor_lamp-03": lambda m: F.floor_lamp(m, 1.50, shade="box", base=0.13, shade_radius=0.17),
}
