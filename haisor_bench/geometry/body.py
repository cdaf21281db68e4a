"""The bodies whose free space and reach the metrics measure: the paper's adult, a wheelchair
user and a child. Every figure is here, with its source; the adult is the default, so that
every number the paper's metrics give stays as it is."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from haisor_bench.errors import InputError


@dataclass(frozen=True)
class Body:
    """A person's footprint and clearance rule for free space, and the handles they can take
    (§5.1 and beyond it)."""

    name: str
    width: float
    """m, the footprint ellipse's axis across the body (along x at yaw 0)."""
    depth: float
    """m, the axis front to back."""
    height: float
    """m: parts whose bottom is higher do not block the body."""
    turning_diameter: float | None = None
    """m: a free region counts only if a disc this wide fits somewhere in it, a place to turn
    round (None: the body turns on the spot, as the paper's adult)."""
    reach: tuple[float, float] = (0.0, math.inf)
    """m above the floor, the lowest and highest handle the person can take: a part whose
    closed handle is outside scores p = 0 (the paper's adult: every handle)."""
    source: str = ""
    """Where the figures come from."""


ADULT = Body("adult", width=0.75, depth=0.55, height=1.80,
             source="the paper's ellipse (§5.1): 0.75 × 0.55 m, below 1.80 m")
WHEELCHAIR = Body("wheelchair", width=0.80, depth=0.80, height=1.30, turning_diameter=1.50, reach=(0.38, 1.22),
                  source="passage 0.80 m wide (ISO 21542's least clear width of a door; ADA 2010 §404.2.3: "
                         "32 in, 0.81 m), turning circle 1.50 m (ISO 21542; ADA 2010 §304.3.1: 60 in, 1.52 m), "
                         "a seated user's head at about 1.30 m, handles 0.38–1.22 m high (ADA 2010 §308.2.1, "
                         "unobstructed forward reach: 15–48 in)")
CHILD = Body("child", width=0.45, depth=0.33, height=1.25, reach=(0.0, 1.02),
             source="the adult's ellipse scaled by the shoulder breadth of a 6–8-year-old to an adult's "
                    "(about 0.28 against 0.46 m), stature about 1.25 m, handles up to 1.02 m high (ADA 2010 "
                    "advisory 308.1, children of 5–8: 40 in; standing, a child crouches to the floor as "
                    "the adult does)")
BODIES: dict[str, Body] = {body.name: body for body in (ADULT, WHEELCHAIR, CHILD)}
BodyName = Literal["adult", "wheelchair", "child"]


def measured_manipulation(body: Body, manip: str) -> str:
    """The fidelity ``body``'s manipulation is measured at when ``manip`` is asked for: the
    humanoid of the physics trial is an adult, so another body's trial is the kinematic one,
    with its footprint and reach."""
    return "kinematic" if manip == "physics" and body != ADULT else manip


def body_named(name: str) -> Body:
    """The body of ``--body NAME``; another name is bad input listing the bodies."""
    try:
        return BODIES[name]
    except KeyError:
        raise InputError(f"unknown body {name!r} (one of {', '.join(BODIES)})") from None
