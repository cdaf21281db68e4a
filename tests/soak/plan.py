"""Which scene of the soak set has which fault.

Scene ``i`` (id ``soak-NNN``) has a fault when ``i % EVERY == FIRST``, of the kind
``KINDS[(i // EVERY) % 3]``: the agent raises in its episode, the manipulation trial of the
agent's result gives NaN, or the test cuts the scene's file short.
"""

EVERY, FIRST = 20, 3
KINDS = ("agent", "nan", "file")


def fault_of(index: int) -> str | None:
    return KINDS[(index // EVERY) % len(KINDS)] if index % EVERY == FIRST else None


def index_of(scene_id: str) -> int:
    return int(scene_id.removeprefix("soak-"))
