"""Typed analysis results: one frozen dataclass per analysis, each with ``to_json()`` and ``report_lines()``.

``to_json()`` is what ``analysis.json`` holds (docs/guide/outputs.md); ``report_lines()`` is what
``taichi-mps analyze`` prints (:mod:`taichi_mps.analysis.report`).  Every result is also a read-only
mapping over its JSON, so a script reads ``result["bodies"]["box"]["decay"]["period"]`` as before.
"""
from __future__ import annotations

import dataclasses
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Optional

from taichi_mps.analysis import report


def _plain(value):
    """A deep copy of ``value`` as JSON holds it (tuples to lists, NaN kept)."""
    return json.loads(json.dumps(value))


def _holds_results(value) -> bool:
    return isinstance(value, dict) and bool(value) and all(isinstance(v, _Result) for v in value.values())


def _copy(value):
    """``value`` as a result keeps it: results themselves, plain JSON values as deep copies."""
    return value if isinstance(value, _Result) or _holds_results(value) else _plain(value)


class _Result(Mapping):
    """The mapping view shared by the results: ``result[key]`` reads ``result.to_json()[key]``."""

    def to_json(self) -> dict:
        """The result as ``analysis.json`` holds it: the fields that are set, in declaration order."""
        out = {}
        for f in dataclasses.fields(self):
            if f.metadata.get("json", True):
                value = getattr(self, f.name)
                if value is not None:
                    out[f.name] = (value.to_json() if isinstance(value, _Result) else
                                   {k: v.to_json() for k, v in value.items()} if _holds_results(value) else
                                   _plain(value))
        return out

    def report_lines(self) -> list[str]:
        raise NotImplementedError

    @cached_property
    def _json(self) -> dict:
        return self.to_json()

    def __getitem__(self, key):
        return self._json[key]

    def __iter__(self):
        return iter(self._json)

    def __len__(self):
        return len(self._json)

    @classmethod
    def from_json(cls, data: Mapping, **extra):
        """The result from its JSON (``analysis.json``'s section); a key the class does not declare is an
        error, so a new section must be declared before an analysis can return it."""
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - names)
        if unknown:
            raise KeyError(f"{cls.__name__} has no field for {', '.join(unknown)}")
        return cls(**{k: _copy(v) for k, v in data.items()}, **extra)


@dataclass(frozen=True, eq=False)
class TankAnalysis(_Result):
    """A moving tank's steady response against linear sloshing theory (:func:`~taichi_mps.analysis.tank.analyze_tank`):
    the first harmonic of each elevation gauge and of the load at the forcing period, and the free sloshing
    after the motion stops."""

    motion: str
    period: float
    window: list
    natural_periods: Optional[list]
    gauges: dict
    load: Optional[dict] = None
    free: Optional[dict] = None

    def to_json(self) -> dict:
        out = super().to_json()
        out.setdefault("natural_periods", None)
        out.setdefault("load", None)
        return out

    def report_lines(self) -> list[str]:
        return report.tank_lines(self.to_json())


@dataclass(frozen=True, eq=False)
class BodyAnalysis(_Result):
    """One body's analysis (:func:`~taichi_mps.analysis.bodies.analyze_bodies`): the sections its record
    calls for, each the JSON section docs/guide/outputs.md describes (None where it does not apply)."""

    hydrostatics: Optional[dict] = None          # the body's floating draft, GM and C44
    forced: Optional[dict] = None                 # a forced motion: added inertia and damping
    roll_note: Optional[str] = None
    decay: Optional[dict] = None                  # a free roll decay: period and amplitude ratio
    potential_flow: Optional[dict] = None         # open water's theory for the same case
    potential_flow_tank: Optional[dict] = None    # the theory beside this tank's paddle
    period_error: Optional[float] = None
    irregular: Optional[dict] = None              # significant responses and transfer functions
    waves_note: Optional[str] = None
    window_end_note: Optional[str] = None
    encounter: Optional[dict] = None              # a drifting body's encounter frequency
    waves: Optional[dict] = None                  # the steady roll in regular waves
    waves_translation: Optional[dict] = None      # the steady surge and heave in regular waves
    one_period_start: Optional[float] = None
    wave_loads: Optional[dict] = None             # a held body's loads in regular waves
    peak_loads: Optional[dict] = None             # a held body's loads under a solitary wave
    heave_decay: Optional[dict] = None
    surge_decay: Optional[dict] = None
    moorings: Optional[dict] = None
    extremes: Optional[dict] = None
    name: str = field(default="", metadata={"json": False})

    def report_lines(self, gauges: Optional[dict] = None) -> list[str]:
        """``gauges``: the run's gauge analyses, for the measured heights beside the tank theory's."""
        return report.body_lines(self.name, self.to_json(), gauges or {})

    def headline_values(self) -> dict:
        """The body's headline numbers as flat ``<body>.<quantity>`` columns (a sweep's row): the steady
        response in waves and its RAO, a held body's wave loads, the significant responses in an irregular sea,
        the decay period and the forced motion's coefficients, each beside its potential-flow value."""
        out, name, b = {}, self.name, self.to_json()
        if "waves" in b:
            out[f"{name}.amplitude_deg"] = b["waves"]["amplitude_deg"]
            out[f"{name}.rao"] = b["waves"]["rao"]
            f = b["waves"].get("free_transient")
            if f is not None:      # the steady part with the free roll fitted beside it
                out[f"{name}.steady_amplitude_deg"] = f["amplitude_deg"]
                out[f"{name}.beats_in_window"] = f["beats_in_window"]
            if "potential_flow" in b:
                out[f"{name}.rao_potential_flow"] = b["potential_flow"]["rao"]
        elif "waves_note" in b:    # why there is no steady response (a record too short, ...)
            out[f"{name}.note"] = b["waves_note"]
        for dof, r in b.get("waves_translation", {}).items():      # surge and heave, where free
            out[f"{name}.{dof}_amplitude"] = r["amplitude"]
            out[f"{name}.{dof}_rao"] = r["rao"]
            if f"{dof}_rao" in b.get("potential_flow", {}):
                out[f"{name}.{dof}_rao_potential_flow"] = b["potential_flow"][f"{dof}_rao"]
        for column, r in b.get("wave_loads", {}).items():       # a body held in the waves
            if column != "window":
                out[f"{name}.{column}_amplitude"] = r["amplitude"]
                if "per_wave_amplitude" in r:
                    out[f"{name}.{column}_per_wave"] = r["per_wave_amplitude"]
                for theory, suffix in (("potential_flow", "potential_flow"), ("potential_flow_tank", "tank")):
                    th = b.get(theory, {}).get("exciting", {}).get(column)
                    if th is not None:
                        out[f"{name}.{column}_amplitude_{suffix}"] = th["amplitude"]
        for dof, r in b.get("irregular", {}).items():             # free in an irregular sea
            if isinstance(r, dict) and "significant_amplitude" in r:
                out[f"{name}.{dof}_significant"] = r["significant_amplitude"]
                for theory, suffix in (("potential_flow", "potential_flow"), ("potential_flow_tank", "tank")):
                    if theory in r:
                        out[f"{name}.{dof}_significant_{suffix}"] = r[theory]["significant_amplitude"]
        if "decay" in b:
            out[f"{name}.period"] = b["decay"]["period"]
        if "forced" in b:
            out[f"{name}.added_inertia"] = b["forced"]["added_inertia"]
            out[f"{name}.damping"] = b["forced"]["damping"]
        return out


@dataclass(frozen=True, eq=False)
class RunAnalysis(_Result):
    """Every analysis a run's scene calls for (:func:`~taichi_mps.analysis.run.analyze_run`): the waves at
    each gauge against theory (regular, solitary or irregular), the reflection, the run-up, the bodies and
    the moving tank."""

    window: dict = field(default_factory=dict)
    gauges: dict = field(default_factory=dict)
    bodies: Optional[dict[str, BodyAnalysis]] = None
    runup: Optional[dict] = None
    tank: Optional[TankAnalysis] = None
    reflection: Optional[dict] = None
    celerity: Optional[dict] = None
    theory: Optional[dict] = None
    gauge_types: tuple = field(default=(), metadata={"json": False})
    run_dir: str = field(default="", metadata={"json": False})

    @classmethod
    def from_json(cls, data: Mapping, **extra):
        data = dict(data)
        if data.get("tank") is not None and not isinstance(data["tank"], TankAnalysis):
            data["tank"] = TankAnalysis.from_json(data["tank"])
        if data.get("bodies") is not None:
            data["bodies"] = {name: BodyAnalysis.from_json(b, name=name) for name, b in data["bodies"].items()}
        return super().from_json(data, **extra)

    def headline_values(self) -> dict:
        """The run's headline numbers as flat columns (a sweep's row): each body's
        (:meth:`BodyAnalysis.headline_values`), each gauge's height and period (a solitary wave's crest, an
        irregular sea's H_m0, T_p, T_m01), the reflection coefficient and the run-up."""
        out, j = {}, self.to_json()
        for b in (self.bodies or {}).values():
            out.update(b.headline_values())
        for name, g in j.get("gauges", {}).items():
            if "crest" in g:            # a solitary wave's crest
                out[f"{name}.crest"] = g["crest"]
                continue
            if "Hm0" in g:              # an irregular sea
                for k in ("Hm0", "Hm0_theory", "Tp", "Tm01", "correlation"):
                    out[f"{name}.{k}"] = g[k]
                continue
            out[f"{name}.height"] = g.get("height")
            out[f"{name}.period"] = g.get("period")
        if "reflection_coefficient" in j.get("reflection", {}):   # a beach's or a sponge's sweep
            out["reflection_coefficient"] = j["reflection"]["reflection_coefficient"]
        for name, r in j.get("runup", {}).items():
            for k in ("highest", "runup", "rundown", "amplitude", "amplitude_ratio"):
                if k in r:
                    out[f"{name}.{k}"] = r[k]
            if "runup" in r.get("theory", {}):
                out[f"{name}.runup_synolakis"] = r["theory"]["runup"]
        return out

    @property
    def wave(self) -> Optional[str]:
        """The wave-maker's wave where its theory says so (``solitary``, ``irregular``); else None."""
        return (self.theory or {}).get("wave")

    def report_lines(self) -> list[str]:
        if self.tank is not None:
            return self.tank.report_lines()
        j = self.to_json()
        bodies = [line for b in (self.bodies or {}).values() for line in b.report_lines(self.gauges)]
        if self.wave == "solitary":
            return report.solitary_lines(j) + bodies
        if self.wave == "irregular":
            return report.irregular_lines(j) + bodies
        lines = report.regular_lines(j) + bodies
        if self.reflection is not None:
            lines += report.regular_reflection_lines(self.reflection)
        if not (self.gauges or self.runup or self.bodies or self.reflection is not None):
            kinds = sorted(set(self.gauge_types)) or ["none"]
            lines.append(f"nothing to analyse in {self.run_dir}: analyze reads elevation and runup gauges and bodies, "
                         f"and this run has none (its gauges: {', '.join(kinds)}; their records are in gauges.csv)")
        return lines
