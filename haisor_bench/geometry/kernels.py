"""Compiled inner loops of the geometry: polygon clipping, box-box and box-wall overlap,
and ellipse tests. Footprints are convex polygons in the (x, z) plane, counter-clockwise,
stored as (n, 2) arrays; boxes are yaw-only, so their volume overlap is footprint
intersection area × vertical overlap, exactly."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def polygon_area(poly, n):
    area = 0.0
    for i in range(n):
        j = (i + 1) % n
        area += poly[i, 0] * poly[j, 1] - poly[j, 0] * poly[i, 1]
    return 0.5 * area


@njit(cache=True)
def clip_area(subject, n, clip, m):
    """Area of ``subject`` (any simple polygon, n vertices) inside the convex
    counter-clockwise polygon ``clip`` (m vertices): Sutherland–Hodgman clipping. For a
    non-convex subject the clipped outline may contain zero-width bridges; its shoelace
    area is still exact."""
    size = n + m + 2
    buf_a = np.empty((size * 2, 2))
    buf_b = np.empty((size * 2, 2))
    for i in range(n):
        buf_a[i, 0] = subject[i, 0]
        buf_a[i, 1] = subject[i, 1]
    count = n
    src, dst = buf_a, buf_b
    for e in range(m):
        ax, az = clip[e, 0], clip[e, 1]
        bx, bz = clip[(e + 1) % m, 0], clip[(e + 1) % m, 1]
        ex, ez = bx - ax, bz - az
        out = 0
        for i in range(count):
            px, pz = src[i, 0], src[i, 1]
            qx, qz = src[(i + 1) % count, 0], src[(i + 1) % count, 1]
            sp = ex * (pz - az) - ez * (px - ax)
            sq = ex * (qz - az) - ez * (qx - ax)
            if sq >= 0.0:
                if sp < 0.0:
                    t = sp / (sp - sq)
                    dst[out, 0] = px + t * (qx - px)
                    dst[out, 1] = pz + t * (qz - pz)
                    out += 1
                dst[out, 0] = qx
                dst[out, 1] = qz
                out += 1
            elif sp >= 0.0:
                t = sp / (sp - sq)
                dst[out, 0] = px + t * (qx - px)
                dst[out, 1] = pz + t * (qz - pz)
                out += 1
        count = out
        if count == 0:
            return 0.0
        src, dst = dst, src
    return abs(polygon_area(src, count))


@njit(cache=True)
def box_overlap_volume(poly_a, na, ya0, ya1, poly_b, nb, yb0, yb1):
    """Intersection volume of two vertical prisms with convex footprints."""
    dy = min(ya1, yb1) - max(ya0, yb0)
    if dy <= 0.0:
        return 0.0
    return clip_area(poly_a, na, poly_b, nb) * dy


@njit(cache=True)
def _seg_dist2(px, pz, ax, az, bx, bz):
    ex, ez = bx - ax, bz - az
    ll = ex * ex + ez * ez
    t = 0.0
    if ll > 0.0:
        t = ((px - ax) * ex + (pz - az) * ez) / ll
        t = min(1.0, max(0.0, t))
    dx, dz = ax + t * ex - px, az + t * ez - pz
    return dx * dx + dz * dz


@njit(cache=True)
def _unit_frame(px, pz, a, b, cos_t, sin_t, x, z):
    """(x, z) in the frame where the ellipse at (px, pz) is the unit circle."""
    dx, dz = x - px, z - pz
    return (dx * cos_t + dz * sin_t) / a, (-dx * sin_t + dz * cos_t) / b


@njit(cache=True)
def ellipse_hits_convex(px, pz, a, b, cos_t, sin_t, poly, n):
    """Whether the ellipse centred at (px, pz) with semi-axis ``a`` along (cos_t, sin_t)
    and ``b`` across it overlaps the convex counter-clockwise polygon (touching does not
    count). Works in the frame where the ellipse is the unit circle, vertex by vertex
    (no scratch arrays: it runs millions of times a search)."""
    inside = True
    for k in range(n):
        j = (k + 1) % n
        uk, vk = _unit_frame(px, pz, a, b, cos_t, sin_t, poly[k, 0], poly[k, 1])
        uj, vj = _unit_frame(px, pz, a, b, cos_t, sin_t, poly[j, 0], poly[j, 1])
        if (uj - uk) * (0.0 - vk) - (vj - vk) * (0.0 - uk) < 0.0:
            inside = False
            break
    if inside:
        return True
    for k in range(n):
        j = (k + 1) % n
        uk, vk = _unit_frame(px, pz, a, b, cos_t, sin_t, poly[k, 0], poly[k, 1])
        uj, vj = _unit_frame(px, pz, a, b, cos_t, sin_t, poly[j, 0], poly[j, 1])
        if _seg_dist2(0.0, 0.0, uk, vk, uj, vj) < 1.0:
            return True
    return False


@njit(cache=True)
def point_in_polygon(px, pz, poly, n):
    inside = False
    j = n - 1
    for i in range(n):
        xi, zi, xj, zj = poly[i, 0], poly[i, 1], poly[j, 0], poly[j, 1]
        if (zi > pz) != (zj > pz):
            x_cross = xi + (pz - zi) * (xj - xi) / (zj - zi)
            if px < x_cross:
                inside = not inside
        j = i
    return inside


@njit(cache=True)
def ellipse_inside_polygon(px, pz, a, b, cos_t, sin_t, poly, n):
    """Whether the ellipse lies inside the simple polygon (touching an edge is inside)."""
    if not point_in_polygon(px, pz, poly, n):
        return False
    for k in range(n):
        j = (k + 1) % n
        dxa, dza = poly[k, 0] - px, poly[k, 1] - pz
        dxb, dzb = poly[j, 0] - px, poly[j, 1] - pz
        ua, va = (dxa * cos_t + dza * sin_t) / a, (-dxa * sin_t + dza * cos_t) / b
        ub, vb = (dxb * cos_t + dzb * sin_t) / a, (-dxb * sin_t + dzb * cos_t) / b
        if _seg_dist2(0.0, 0.0, ua, va, ub, vb) < 1.0 - 1e-12:
            return False
    return True
