"""Furniture families. Each function returns a complete ModelSpec in furniture
coordinates (floor at y = 0, front +z); parameters are real sizes in metres."""

from __future__ import annotations

from haisor_bench.assets.builder.parts import (
    FRONT, REVEAL, Case, add_case, add_drawer, add_legs, leg_pieces, slab,
)
from haisor_bench.assets.builder.spec import LinkSpec, ModelSpec, Piece
from haisor_bench.assets.mesh import frustum_mesh


def storage(model_id: str, category: str, case: Case) -> ModelSpec:
    """Case furniture: nightstands, dressers, wardrobes, cabinets, TV stands, shelves."""
    spec = ModelSpec(model_id, category, "StorageFurniture")
    add_case(spec, case)
    return spec


def table(model_id: str, category: str, width: float, depth: float, height: float, *,
          top: str = "rect", thickness: float = 0.03, legs: str = "square", leg_size: float = 0.05,
          apron: float = 0.0, drawers: tuple[tuple[float, float], ...] = (),
          pedestals: tuple[tuple[str, Case], ...] = (), mirror: tuple[float, float] | None = None,
          lower_shelf: bool = False) -> ModelSpec:
    """Tables, desks and dressing tables.

    Args:
        top: "rect" or "round" (a disc of diameter ``width``).
        legs: "square", "round", "tapered", "pedestal" (one central column) or "none"
            (when pedestals carry the top).
        apron: height of the frame under the top (0 for none).
        drawers: apron drawers as (x centre, width) at the front.
        pedestals: ("left" | "right", Case) drawer or door pedestals under the top.
        mirror: (width, height) of a mirror standing on the back of the top.
    """
    W, D, H, t = width, depth, height, thickness
    spec = ModelSpec(model_id, category, "Table")
    y_top = H - t
    if top == "round":
        top_meshes = [frustum_mesh((0.0, 0.0), y_top, H, W / 2, W / 2, segments=24)]
    else:
        top_meshes = [slab(-W / 2, W / 2, y_top, H, -D / 2, D / 2)]
    top_pieces = [Piece("tabletop", top_meshes)]
    inset = 0.04
    ax0, ax1, az0, az1 = -W / 2 + inset, W / 2 - inset, -D / 2 + inset, D / 2 - inset
    if apron:
        ay0 = y_top - apron
        a = 0.02
        top_pieces += [
            Piece("apron", [slab(ax0, ax0 + a, ay0, y_top, az0, az1)]),
            Piece("apron", [slab(ax1 - a, ax1, ay0, y_top, az0, az1)]),
            Piece("apron", [slab(ax0 + a, ax1 - a, ay0, y_top, az0, az0 + a)]),
        ]
        # The front apron is cut where drawers open.
        cuts = sorted((cx - w / 2, cx + w / 2) for cx, w in drawers)
        x = ax0 + a
        for c0, c1 in cuts + [(ax1 - a, ax1 - a)]:
            if c0 - x > 1e-6:
                top_pieces.append(Piece("apron", [slab(x, c0, ay0, y_top, az1 - a, az1)]))
            x = c1
    top_index = spec.add(LinkSpec("tabletop", "heavy", top_pieces))

    leg_x = W / 2 - inset - leg_size / 2 if apron else W / 2 - 0.05
    leg_z = D / 2 - inset - leg_size / 2 if apron else D / 2 - 0.05
    if drawers:
        ay0 = y_top - apron
        clear = leg_x - leg_size / 2 - 0.005
        for cx, w in drawers:
            if legs != "pedestal" and abs(cx) + w / 2 + 0.012 > clear:
                raise ValueError(f"{model_id}: drawer at x={cx} (width {w}) runs into the legs")
        drawer_depth = min(0.45, D - 2 * inset - 0.08)
        for cx, w in drawers:
            x0, x1 = cx - w / 2, cx + w / 2
            housing = [
                Piece("drawer_housing", [slab(x0 - 0.012, x1 + 0.012, ay0 - 0.012, ay0,
                                               az1 - drawer_depth - 0.02, az1)]),
                Piece("drawer_housing", [slab(x0 - 0.012, x0, ay0, y_top, az1 - drawer_depth - 0.02, az1)]),
                Piece("drawer_housing", [slab(x1, x1 + 0.012, ay0, y_top, az1 - drawer_depth - 0.02, az1)]),
            ]
            spec.links[top_index].pieces.extend(housing)
            add_drawer(spec, top_index, (x0 + REVEAL, x1 - REVEAL, ay0 + REVEAL, y_top - REVEAL),
                       (x0, x1, ay0, y_top), az1, az1 - drawer_depth, travel_fraction=0.75)

    corners = [(-leg_x, -leg_z), (leg_x, -leg_z), (-leg_x, leg_z), (leg_x, leg_z)]
    for side, case in pedestals:
        case.x_offset = (W / 2 - case.width / 2 - 0.01) * (1 if side == "right" else -1)
        case.z_offset = -FRONT / 2 - 0.02
        add_case(spec, case, parent=top_index)
        corners = [c for c in corners if (c[0] > 0) != (side == "right")]
    if legs == "pedestal":
        column = 0.05 if W < 0.7 else 0.07
        spec.add(LinkSpec("leg", "static", [
            Piece("leg", [frustum_mesh((0.0, 0.0), 0.03, y_top, column, column)]),
            Piece("base", [frustum_mesh((0.0, 0.0), 0.0, 0.03, 0.32 * W, 0.3 * W, segments=24)]),
        ], parent=top_index))
    elif legs == "panel":
        for x, _ in corners[::2]:
            spec.add(LinkSpec("leg", "static", [Piece("side_panel", [
                slab(x - 0.015, x + 0.015, 0.0, y_top, -D / 2 + 0.03, D / 2 - 0.03)])],
                parent=top_index))
    elif legs != "none":
        add_legs(spec, top_index, corners, 0.0, y_top, leg_size, legs)
    if lower_shelf:
        spec.add(LinkSpec("shelf", "static", [Piece("shelf", [
            slab(-leg_x, leg_x, 0.10, 0.12, -leg_z, leg_z)])], parent=top_index))
    if mirror is not None:
        mw, mh = mirror
        spec.add(LinkSpec("mirror", "static", [
            Piece("mirror_frame", [slab(-mw / 2, mw / 2, H, H + mh, -D / 2 + 0.01, -D / 2 + 0.04)]),
            Piece("mirror_glass", [slab(-mw / 2 + 0.03, mw / 2 - 0.03, H + 0.03, H + mh - 0.03,
                                        -D / 2 + 0.04, -D / 2 + 0.045)]),
        ], parent=top_index))
    return spec


def bed(model_id: str, category: str, width: float, length: float, *, headboard: float = 1.0,
        rail_top: float = 0.4, mattress: float = 0.22, legs: float = 0.15,
        storage_drawers: int = 0) -> ModelSpec:
    """A bed: frame (with feet or, for storage beds, a closed base with drawers opening at
    the foot end), mattress and headboard. The foot end is the front (+z)."""
    W, L = width, length
    spec = ModelSpec(model_id, category, "Bed")
    hb = 0.06
    z0, z1 = -L / 2 + hb, L / 2
    rail = 0.05
    if storage_drawers:
        pieces = [
            Piece("side_rail", [slab(-W / 2, -W / 2 + rail, 0.0, rail_top, z0, z1)]),
            Piece("side_rail", [slab(W / 2 - rail, W / 2, 0.0, rail_top, z0, z1)]),
            Piece("platform", [slab(-W / 2 + rail, W / 2 - rail, rail_top - 0.03, rail_top, z0, z1)]),
            Piece("bottom_panel", [slab(-W / 2 + rail, W / 2 - rail, 0.02, 0.04, z0, z1)]),
        ]
    else:
        pieces = [
            Piece("side_rail", [slab(-W / 2, -W / 2 + rail, legs, rail_top, z0, z1)]),
            Piece("side_rail", [slab(W / 2 - rail, W / 2, legs, rail_top, z0, z1)]),
            Piece("foot_rail", [slab(-W / 2 + rail, W / 2 - rail, legs, rail_top, z1 - rail, z1)]),
            Piece("platform", [slab(-W / 2 + rail, W / 2 - rail, rail_top - 0.05, rail_top - 0.03,
                                    z0, z1 - rail)]),
        ] + leg_pieces([(-W / 2 + 0.03, z1 - 0.03), (W / 2 - 0.03, z1 - 0.03),
                        (-W / 2 + 0.03, z0 + 0.03), (W / 2 - 0.03, z0 + 0.03)], 0.0, legs, 0.06)
    frame = spec.add(LinkSpec("bed_frame", "heavy", pieces))
    spec.add(LinkSpec("mattress", "static", [Piece("mattress", [
        slab(-W / 2 + 0.03, W / 2 - 0.03, rail_top - 0.03, rail_top - 0.03 + mattress,
             z0 + 0.01, z1 - 0.03)])], parent=frame))
    spec.add(LinkSpec("headboard", "static", [Piece("headboard", [
        slab(-W / 2 - 0.02, W / 2 + 0.02, 0.0, headboard, -L / 2, -L / 2 + hb)])], parent=frame))
    if storage_drawers:
        inner = W - 2 * rail
        n = storage_drawers
        divider = 0.018
        w = (inner - (n - 1) * divider) / n
        depth = min(0.7, L * 0.35)
        y0, y1 = 0.04, rail_top - 0.03
        for k in range(n):
            x0 = -W / 2 + rail + k * (w + divider)
            if k:
                spec.links[frame].pieces.append(Piece("divider", [
                    slab(x0 - divider, x0, y0, y1, z1 - depth - 0.03, z1)]))
            add_drawer(spec, frame, (x0 + REVEAL, x0 + w - REVEAL, y0 + REVEAL, y1 - REVEAL),
                       (x0, x0 + w, y0, y1), z1, z1 - depth, travel_fraction=0.8)
    return spec


def chair(model_id: str, width: float, depth: float, seat: float, height: float, *,
          legs: str = "square", seat_thickness: float = 0.04, back_thickness: float = 0.025) -> ModelSpec:
    """A dining or desk chair: seat, legs and backrest as separate parts."""
    W, D = width, depth
    spec = ModelSpec(model_id, "chair", "Chair")
    seat_index = spec.add(LinkSpec("seat", "heavy", [Piece("seat", [
        slab(-W / 2, W / 2, seat - seat_thickness, seat, -D / 2, D / 2)])]))
    inset = 0.035
    add_legs(spec, seat_index, [(-W / 2 + inset, -D / 2 + inset), (W / 2 - inset, -D / 2 + inset),
                                (-W / 2 + inset, D / 2 - inset), (W / 2 - inset, D / 2 - inset)],
             0.0, seat - seat_thickness, 0.035, legs, separate=False)
    spec.add(LinkSpec("chair_back", "static", [
        Piece("back_post", [slab(-W / 2 + 0.01, -W / 2 + 0.04, seat, height, -D / 2, -D / 2 + 0.03)]),
        Piece("back_post", [slab(W / 2 - 0.04, W / 2 - 0.01, seat, height, -D / 2, -D / 2 + 0.03)]),
        Piece("back_surface", [slab(-W / 2 + 0.04, W / 2 - 0.04, seat + 0.18, height - 0.02,
                                    -D / 2 + 0.005, -D / 2 + 0.005 + back_thickness)]),
    ], parent=seat_index))
    return spec


def upholstered(model_id: str, category: str, width: float, depth: float, height: float, *,
                seats: int = 1, arm: float = 0.16, arm_height: float = 0.62, back: float = 0.18,
                seat: float = 0.44, legs: float = 0.1, chaise: float = 0.0) -> ModelSpec:
    """Armchairs and sofas: a seat base with cushions, a backrest and two arms as
    separate parts, on short legs; ``chaise`` > 0 adds an L-shaped extension of that length
    on the right."""
    W, D, H = width, depth, height
    spec = ModelSpec(model_id, category, "Sofa" if category == "sofa" else "Chair")
    x0, x1 = -W / 2 + arm, W / 2 - arm
    zb = -D / 2 + back
    cushion_w = (x1 - x0) / seats
    pieces = [Piece("seat_base", [slab(x0, x1, legs, seat - 0.1, zb, D / 2)])]
    for k in range(seats):
        cx0 = x0 + k * cushion_w
        pieces.append(Piece("seat_cushion", [slab(cx0 + 0.005, cx0 + cushion_w - 0.005, seat - 0.1,
                                                  seat, zb, D / 2 - 0.01)]))
    base = spec.add(LinkSpec("seat", "heavy", pieces))
    spec.add(LinkSpec("sofa_back", "static", [Piece("back", [slab(-W / 2, W / 2, legs, H, -D / 2, zb)])],
                      parent=base))
    spec.add(LinkSpec("arm", "static", [Piece("arm", [slab(-W / 2, x0, legs, arm_height, zb, D / 2)])],
                      parent=base))
    arm_z1 = D / 2 + chaise
    spec.add(LinkSpec("arm", "static", [Piece("arm", [slab(x1, W / 2, legs, arm_height, zb, arm_z1)])],
                      parent=base))
    if chaise:
        cw = min(0.85, (x1 - x0) / 2)
        spec.add(LinkSpec("chaise", "static", [
            Piece("seat_base", [slab(x1 - cw, x1, legs, seat - 0.1, D / 2, D / 2 + chaise)]),
            Piece("seat_cushion", [slab(x1 - cw + 0.005, x1, seat - 0.1, seat, D / 2, D / 2 + chaise - 0.01)]),
        ], parent=base))
    add_legs(spec, base, [(-W / 2 + 0.04, -D / 2 + 0.04), (W / 2 - 0.04, -D / 2 + 0.04),
                          (-W / 2 + 0.04, D / 2 - 0.04), (W / 2 - 0.04, arm_z1 - 0.04)],
             0.0, legs, 0.045, "square", separate=False)
    return spec


def stool(model_id: str, width: float, height: float, *, round_seat: bool = True, n_legs: int = 4,
          cushion: float = 0.04) -> ModelSpec:
    spec = ModelSpec(model_id, "stool", "Chair")
    r = width / 2
    if round_seat:
        seat_mesh = frustum_mesh((0.0, 0.0), height - cushion, height, r, r, segments=20)
    else:
        seat_mesh = slab(-r, r, height - cushion, height, -r, r)
    seat = spec.add(LinkSpec("seat", "heavy", [Piece("seat", [seat_mesh])]))
    if n_legs == 3:
        positions = [(0.0, r * 0.75), (r * 0.65, -r * 0.375), (-r * 0.65, -r * 0.375)]
    else:
        positions = [(sx * r * 0.62, sz * r * 0.62) for sx in (-1, 1) for sz in (-1, 1)]
    add_legs(spec, seat, positions, 0.0, height - cushion, 0.03, "round", separate=False)
    return spec


def ottoman(model_id: str, width: float, depth: float, height: float, *, storage: bool = False,
            round_body: bool = False) -> ModelSpec:
    """A footstool; the storage variant has a lid hinged along its back edge that lifts
    up (a hinge about -x)."""
    W, D, H = width, depth, height
    spec = ModelSpec(model_id, "ottoman", "StorageFurniture" if storage else "Chair")
    feet = 0.04
    if round_body:
        spec.add(LinkSpec("ottoman_body", "heavy", [
            Piece("base", [frustum_mesh((0.0, 0.0), 0.0, feet, 0.42 * W, 0.45 * W, segments=24)]),
            Piece("cushion", [frustum_mesh((0.0, 0.0), feet, H, W / 2, W / 2, segments=24)]),
        ]))
        return spec
    if not storage:
        spec.add(LinkSpec("ottoman_body", "heavy", [
            Piece("cushion", [slab(-W / 2, W / 2, feet, H, -D / 2, D / 2)]),
            *leg_pieces([(sx * (W / 2 - 0.04), sz * (D / 2 - 0.04)) for sx in (-1, 1) for sz in (-1, 1)],
                        0.0, feet, 0.04),
        ]))
        return spec
    wall, lid = 0.02, 0.06
    top = H - lid
    body = spec.add(LinkSpec("ottoman_body", "heavy", [
        Piece("bottom_panel", [slab(-W / 2, W / 2, feet, feet + wall, -D / 2, D / 2)]),
        Piece("side_panel", [slab(-W / 2, -W / 2 + wall, feet + wall, top, -D / 2, D / 2)]),
        Piece("side_panel", [slab(W / 2 - wall, W / 2, feet + wall, top, -D / 2, D / 2)]),
        Piece("back_panel", [slab(-W / 2 + wall, W / 2 - wall, feet + wall, top, -D / 2, -D / 2 + wall)]),
        Piece("front_panel", [slab(-W / 2 + wall, W / 2 - wall, feet + wall, top, D / 2 - wall, D / 2)]),
        *leg_pieces([(sx * (W / 2 - 0.04), sz * (D / 2 - 0.04)) for sx in (-1, 1) for sz in (-1, 1)],
                    0.0, feet, 0.04),
    ]))
    spec.add(LinkSpec("lid", "hinge", [
        Piece("lid_surface", [slab(-W / 2, W / 2, top, H, -D / 2, D / 2)]),
        Piece("handle", [slab(-0.06, 0.06, top + 0.01, top + 0.03, D / 2, D / 2 + 0.02)]),
    ], parent=body, axis_origin=(0.0, top, -D / 2), axis_direction=(-1.0, 0.0, 0.0),
        limit=(0.0, 100.0)))
    return spec


def floor_lamp(model_id: str, height: float, *, shade: str = "cone", base: float = 0.14,
               shade_radius: float = 0.2) -> ModelSpec:
    spec = ModelSpec(model_id, "floor_lamp", "Lamp")
    if shade == "box":
        base_mesh = slab(-base, base, 0.0, 0.03, -base, base)
    else:
        base_mesh = frustum_mesh((0.0, 0.0), 0.0, 0.03, base, base * 0.9, segments=20)
    root = spec.add(LinkSpec("lamp_base", "heavy", [Piece("lamp_base", [base_mesh])]))
    shade_h = 0.3
    spec.add(LinkSpec("lamp_pole", "static", [Piece("lamp_pole", [
        frustum_mesh((0.0, 0.0), 0.03, height - shade_h * 0.5, 0.012, 0.012, segments=10)])], parent=root))
    r = shade_radius
    if shade == "cone":
        shade_mesh = frustum_mesh((0.0, 0.0), height - shade_h, height, r, r * 0.6, segments=20)
    elif shade == "drum":
        shade_mesh = frustum_mesh((0.0, 0.0), height - shade_h, height, r, r, segments=20)
    else:
        shade_mesh = slab(-r, r, height - shade_h, height, -r, r)
    spec.add(LinkSpec("lamp_shade", "static", [Piece("lamp_shade", [shade_mesh])], parent=root))
    return spec
