"""The typed analysis results: JSON round trip, the mapping view, declared sections, report lines."""
import json
import math

import pytest

from taichi_mps.analysis.results import BodyAnalysis, RunAnalysis, TankAnalysis


def _run_json():
    return {"window": {}, "gauges": {"g1": {"x": 1.0, "height": 0.02, "period": 0.8, "waves": 5,
                                            "phase_lag_periods": 0.01}},
            "bodies": {"box": {"hydrostatics": {"C44": 1.5}, "decay": {"period": 1.03, "amplitude_ratio_per_cycle": 0.5},
                               "extremes": {"roll": {"min": -5.0, "max": 5.0}}}},
            "reflection": {"gauges": ["g1", "g2"], "reflection_coefficient": 0.123},
            "theory": {"period": 0.8, "height": 0.02, "k": 6.3, "kh": 5.7, "stroke": 0.01, "group_velocity": 0.62}}


def test_a_run_analysis_round_trips_through_json_and_reads_as_a_mapping():
    data = _run_json()
    r = RunAnalysis.from_json(data, gauge_types=("elevation",), run_dir="x")
    assert r.to_json() == data
    assert json.loads(json.dumps(r.to_json())) == data           # what analysis.json holds
    assert isinstance(r.bodies["box"], BodyAnalysis) and r.bodies["box"].decay["period"] == 1.03
    assert r["bodies"]["box"]["decay"]["period"] == 1.03 and "tank" not in r and r.get("tank") is None
    assert set(r) == set(data)
    r.to_json()["gauges"]["g1"]["height"] = 1.0                 # copies: the result cannot be changed through
    data["gauges"]["g1"]["height"] = 2.0                         # its JSON nor through the data it was made of
    assert r.gauges["g1"]["height"] == 0.02 and r["gauges"]["g1"]["height"] == 0.02


def test_a_section_no_result_declares_is_refused():
    data = _run_json()
    data["bodies"]["box"]["new_section"] = {}
    with pytest.raises(KeyError, match="BodyAnalysis has no field for new_section"):
        RunAnalysis.from_json(data)
    with pytest.raises(KeyError, match="RunAnalysis has no field for extra"):
        RunAnalysis.from_json({**_run_json(), "extra": 1})


def test_the_report_lines_come_from_the_result():
    lines = RunAnalysis.from_json(_run_json(), gauge_types=("elevation",)).report_lines()
    assert lines[0] == "g1: H = 0.02 m, T = 0.8 s over 5 waves, phase +0.010 T against linear theory"
    assert lines[1] == "box: damped roll period 1.03 s, amplitude ratio per cycle 0.500"
    assert lines[2] == "box: over the record, roll -5 to +5 deg"
    assert lines[-1] == "reflection coefficient 0.123 (gauges g1, g2)"
    empty = RunAnalysis.from_json({"window": {}, "gauges": {}}, gauge_types=("pressure",), run_dir="runs/a")
    assert empty.report_lines() == ["nothing to analyse in runs/a: analyze reads elevation and runup gauges and "
                                    "bodies, and this run has none (its gauges: pressure; their records are in "
                                    "gauges.csv)"]


def test_a_tank_analysis_keeps_its_null_sections():
    t = TankAnalysis.from_json({"motion": "roll", "period": 1.5, "window": [6.0, None], "natural_periods": None,
                                "gauges": {}, "load": None})
    assert t.to_json() == {"motion": "roll", "period": 1.5, "window": [6.0, None], "natural_periods": None,
                           "gauges": {}, "load": None}
    assert t.report_lines()[-1] == "no whole forcing period in the window: the record is too short"
    assert math.isnan(RunAnalysis.from_json({"gauges": {"g": {"height": math.nan}}}).gauges["g"]["height"])
