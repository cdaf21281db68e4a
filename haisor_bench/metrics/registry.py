"""The metric registry: each metric's name, how it is computed, which way is better, how
it is printed and titled. ``compute_metrics``, the runner's result rows and the report's
columns all read it, so a metric is added in one place."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, Literal

from haisor_bench.registry import Registry

if TYPE_CHECKING:
    import numpy as np

    from haisor_bench.geometry import PartTrial, SceneGeometry
    from haisor_bench.geometry.openings import OpeningState
    from haisor_bench.metrics.rationality import Rationality
    from haisor_bench.scene.model import Scene


@dataclass(frozen=True)
class MetricInputs:
    """What the metrics of one scene are computed from."""

    scene: Scene
    geometry: SceneGeometry
    trials: list[PartTrial]
    """One manipulation trial per openable part (empty when manipulation is not measured)."""
    rationality: Rationality | None
    """Regressor B, or None when the accuracy is not asked for."""
    memo: dict = field(default_factory=dict, compare=False, repr=False)
    """What several metrics of the scene share (the walkability rasters of ``metrics.others``)."""

    @cached_property
    def openings(self) -> list[OpeningState]:
        """Every door and window against the furniture (``geometry.openings``)."""
        from haisor_bench.geometry.openings import opening_states

        return opening_states(self.geometry.layout, self.scene.room, self.scene.openings)

    @cached_property
    def entrance(self) -> np.ndarray | None:
        """The free-space cells a person entering by a door reaches; None without doors."""
        from haisor_bench.geometry.openings import entrance_cells, entrance_component

        if not any(o.kind == "door" for o in self.scene.openings):
            return None
        entry = entrance_cells(self.geometry.grid, self.scene.room, self.scene.openings)
        return entrance_component(self.geometry.valid_cells(), entry)


@dataclass(frozen=True)
class Metric:
    name: str
    title: str
    compute: Callable[[MetricInputs], Any]
    better: Literal["higher", "lower"] | None = None
    """Which way is better; None for counts that only explain another metric."""
    digits: int = 2
    """Decimals in tables."""
    unit: str = ""
    """Printed before the arrow in a column title, e.g. "%"."""
    column: bool = False
    """One of the report's columns (the paper's Table 1 metrics)."""
    table: str | None = None
    """A second table of the report that has this metric as a column (``report --metrics
    TABLE``), for metrics of this suite outside the paper's table."""

    @property
    def arrow(self) -> str:
        return {"higher": "↑", "lower": "↓", None: ""}[self.better]

    @property
    def heading(self) -> str:
        """The column title: "Accuracy (%, ↑)"."""
        inside = ", ".join(x for x in (self.unit, self.arrow) if x)
        return f"{self.title} ({inside})" if inside else self.title


METRICS: Registry[Metric] = Registry("metric")
"""This suite's metrics: every run's rows and the paper's table."""
METRIC_SUITES: dict[str, Registry[Metric]] = {"haisor": METRICS}
"""Metric sets by name: this suite's and other benchmarks' (``metrics.others``)."""


def register_metric(metric: Metric) -> Metric:
    METRICS.add(metric.name, metric, metric.title)
    return metric


def table_metrics(table: str = "haisor") -> list[Metric]:
    """The columns of a table, in order: a suite's own, or one of ``second_tables()``."""
    if table in METRIC_SUITES:
        return [m for m in METRIC_SUITES[table].entries() if m.column]
    columns = [m for m in all_metrics() if m.table == table]
    if not columns:
        from haisor_bench.errors import InputError

        raise InputError(f"unknown metric table {table!r} (known: {', '.join(['haisor', *second_tables()])})")
    return columns


def second_tables() -> list[str]:
    """The tables ``report --metrics`` adds: other benchmarks' suites, then this suite's own."""
    others = [name for name in METRIC_SUITES if name != "haisor"]
    return others + list(dict.fromkeys(m.table for m in all_metrics() if m.table))


def metric_suite(name: str) -> Registry[Metric]:
    if name not in METRIC_SUITES:
        from haisor_bench.errors import InputError

        raise InputError(f"unknown metric suite {name!r} (known: {', '.join(METRIC_SUITES)})")
    return METRIC_SUITES[name]


def all_metrics() -> list[Metric]:
    """Every suite's metrics: the fields of a result row."""
    return [m for suite in METRIC_SUITES.values() for m in suite.entries()]
