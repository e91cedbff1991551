"""What ``analyze`` prints: report lines of each analysis's JSON section, against its theory.

The functions format, they compute nothing: every number is already in the analysis
(:mod:`taichi_mps.analysis.results`, whose ``report_lines()`` call them).
"""
from __future__ import annotations

import math


def _gauge_lines(gauges, line_of, notes=("covered_note",)) -> list[str]:
    """Per gauge ``line_of(name, g)``, or its ``note`` where it has no waves; then its ``notes``."""
    lines = []
    for name, g in gauges.items():
        if "note" in g:
            lines.append(f"{name}: {g['note']}")
            continue
        lines.append(line_of(name, g))
        lines += [f"{name}: {g[key]}" for key in notes if key in g]
    return lines


def regular_lines(result) -> list[str]:
    """Each gauge's height, period and phase against linear theory, and the run-up."""
    lines = _gauge_lines(result["gauges"], lambda name, g: (
        f"{name}: H = {g['height']:.4g} m, T = {g['period']:.4g} s over {g['waves']} waves"
        + (f", phase {g['phase_lag_periods']:+.3f} T against linear theory" if "phase_lag_periods" in g else "")))
    return lines + runup_lines(result.get("runup", {}))


def runup_lines(runup) -> list[str]:
    """Each run-up gauge's run-up, run-down and swash amplitude against linear shallow-water theory (without a
    wave-maker: the highest edge)."""
    lines = []
    for name, r in runup.items():
        if "theory" not in r:             # no wave-maker: the highest edge only
            lines.append(f"{name}: highest edge {r['highest'] * 1000:.3g} mm above the still water at "
                                f"t = {r['time_of_highest']:.4g} s")
            continue
        th = r["theory"]
        if "note" in r:
            lines.append(f"{name}: {r['note']}")
            continue
        lines.append(f"{name}: runup {r['runup'] * 1000:.3g} mm, rundown {r['rundown'] * 1000:.3g} mm, amplitude "
                            f"{r['amplitude'] * 1000:.3g} mm ({r['amplitude_ratio']:.3g} x the incident "
                            f"{th['incident_amplitude'] * 1000:.3g} mm, {th['incident_from']}), T = {r['period']:.4g} s over "
                            f"{r['waves']} swashes; linear shallow-water theory {th['amplitude'] * 1000:.3g} mm "
                            f"({th['amplitude_ratio']:.3g} x; kh = {th['kh']:.3g})")
    return lines


def regular_reflection_lines(r) -> list[str]:
    """The two-gauge reflection coefficient of a regular wave, or why there is none (of any split)."""
    if "reflection_coefficient" in r:
        return [f"reflection coefficient {r['reflection_coefficient']:.3f} (gauges {', '.join(r['gauges'])})"]
    return ["no reflection coefficient" + (f" from gauges {', '.join(r['gauges'])}" if r["gauges"] else "")
            + f": {r['error']}"]


def solitary_lines(result) -> list[str]:
    """The solitary wave's crests and celerity against Boussinesq theory, and its run-up against Synolakis."""
    th = result["theory"]

    def crest(name, g):
        line = (f"{name}: crest {g['crest'] * 1000:.3g} mm at {g['crest_time']:.4g} s (Boussinesq: "
                f"{th['height'] * 1000:.3g} mm at {g['arrival_theory']:.4g} s)")
        if "height_error" in g:
            return line + f", {g['height_error']:+.1%} in height, {g['arrival_error'] * 1000:+.3g} ms in arrival"
        return line + ", over the beach, where the wave shoals"

    lines = _gauge_lines(result["gauges"], crest, ("reflection_note", "covered_note"))
    if "celerity" in result:
        c = result["celerity"]
        lines.append(f"celerity {c['measured']:.4g} m/s between x = {c['between'][0]:g} and {c['between'][1]:g} m "
                     f"(sqrt(g (h + H)) = {c['theory']:.4g} m/s, {c['error']:+.1%})")
    for name, r in result.get("runup", {}).items():
        law = r["theory"]
        if "highest" not in r:
            lines.append(f"{name}: no edge read")
            continue
        lines.append(f"{name}: highest edge {r['highest'] * 1000:.3g} mm above the still water at {r['time_of_highest']:.4g} s; "
                     f"Synolakis {law['runup'] * 1000:.3g} mm ({r['ratio']:.3g} x)"
                     + ("; the wave breaks on this beach (his law is for non-breaking waves)" if law["breaks"] else ""))
    return lines


def irregular_lines(result) -> list[str]:
    """Each gauge's H_m0, T_p and T_m01 against linear theory on the same window, and the reflection split."""
    th = result["theory"]
    lines = _gauge_lines(result["gauges"], lambda name, g: (
        f"{name}: H_m0 = {g['Hm0'] * 1000:.4g} mm (linear theory on the same window {g['Hm0_theory'] * 1000:.4g} mm, "
        f"{g['Hm0_error']:+.1%}; target {th['Hm0'] * 1000:.4g} mm), T_p = {g['Tp']:.3g} s (theory {g['Tp_theory']:.3g}, "
        f"target {th['Tp']:.3g}), T_m01 = {g['Tm01']:.3g} s (theory {g['Tm01_theory']:.3g}); H_1/3 = "
        f"{g['H_one_third'] * 1000:.4g} mm, H_max = {g['H_max'] * 1000:.4g} mm over {g['waves']} waves; "
        f"correlation with theory {g['correlation']:.3f} over {g['record_peak_periods']:.3g} peak periods"))
    r = result.get("reflection")
    if r is None:
        return lines
    if "reflection_coefficient" not in r:
        return lines + regular_reflection_lines(r)
    line = (f"reflection coefficient {r['reflection_coefficient']:.3f} (gauges {', '.join(r['gauges'])}, "
            f"{r['spacing_m']:g} m apart, separating {r['resolved_variance_fraction']:.0%} of the target's variance): "
            f"incident H_m0 = {r['incident_Hm0'] * 1000:.4g} mm")
    if r.get("incident_Hm0_error") is not None:
        line += (f" (linear theory over the same frequencies {r['incident_Hm0_theory'] * 1000:.4g} mm, "
                 f"{r['incident_Hm0_error']:+.1%})")
    lines.append(line + f", reflected {r['reflected_Hm0'] * 1000:.4g} mm; on linear theory's sea, which reflects nothing, the "
                 f"same split reads {r['theory_reflection_coefficient']:.3f} (the method's floor on this window)")
    return lines


def surge_decay_lines(name: str, d: dict) -> list[str]:
    """A moored body's free surge: period and decay against potential flow."""
    lines = []
    if "note" in d:
        lines.append(f"{name}: {d['note']}")
    elif d.get("released_at_equilibrium"):
        lines.append(f"{name}: released at the moorings' balance, so no surge decay")
    elif not d.get("periods"):
        lines.append(f"{name}: moored surge: too few turning points for a period (released "
                     f"{d['initial_offset'] * 1000:+.3g} mm off the moorings' balance)")
    else:
        ratio = d["amplitude_ratio_per_cycle"]
        line = (f"{name}: moored surge, first swing {d['periods'][0]:.4g} s, mean period {d['period']:.4g} s, "
                "amplitude ratio per cycle " + (f"{ratio:.3f}" if math.isfinite(ratio) else "(too few turning points)")
                + f", from {d['initial_offset'] * 1000:+.3g} mm off the moorings' balance")
        if "potential_flow" in d:
            pf = d["potential_flow"]
            line += f" (potential flow {pf['period']:.4g} s, radiation only {pf['radiation_amplitude_ratio_per_cycle']:.3f})"
        lines.append(line)
        if "potential_flow_note" in d:
            lines.append(f"{name}: {d['potential_flow_note']}")
    return lines


def body_lines(name: str, b, gauges) -> list[str]:
    """What ``analyze`` prints of one body's analysis (``gauges``: the run's gauge analyses, for the
    measured heights beside the tank theory's)."""
    return [line for section in _BODY_SECTIONS for line in section(name, b, gauges)]


def _decay_lines(name: str, b, gauges) -> list[str]:
    """The roll decay's period and amplitude ratio against potential flow, the heel it settles to."""
    lines = []
    if "decay" in b:
        d = b["decay"]
        line = f"{name}: damped roll period {d['period']:.4g} s, amplitude ratio per cycle {d['amplitude_ratio_per_cycle']:.3f}"
        if "potential_flow" in b:
            pf = b["potential_flow"]
            line += f" (potential flow {pf['period']:.4g} s, radiation only {pf['radiation_amplitude_ratio_per_cycle']:.3f})"
        lines.append(line)
        if "equilibrium_given_deg" in d:
            lines.append(f"{name}: amplitudes about the heel it settles to, {d['equilibrium_deg']:.3g} deg from its "
                         f"extrema (hydrostatics with G in place: {d['equilibrium_given_deg']:.3g} deg)")
        if "equilibrium_note" in d:
            lines.append(f"{name}: {d['equilibrium_note']}")
        if "potential_flow_tank" in b:
            pt = b["potential_flow_tank"]
            lines.append(f"{name}: potential flow beside this tank's left wall: {pt['period']:.4g} s, radiation only "
                         f"{pt['radiation_amplitude_ratio_per_cycle']:.3f} a cycle")
    return lines


def _extremes_lines(name: str, b, gauges) -> list[str]:
    """The record's extremes of each free degree of freedom."""
    lines = []
    if b.get("extremes"):
        parts = [f"{dof} {e['min'] * (1 if dof == 'roll' else 1000):+.3g} to {e['max'] * (1 if dof == 'roll' else 1000):+.3g} "
                 f"{'deg' if dof == 'roll' else 'mm'}" for dof, e in b["extremes"].items()]
        lines.append(f"{name}: over the record, " + ", ".join(parts) + (" (surge and heave from the start)"
                                                                       if set(b["extremes"]) - {"roll"} else ""))
    return lines


def _peak_loads_lines(name: str, b, gauges) -> list[str]:
    """A held body's loads under a solitary wave, from their level before it."""
    lines = []
    if "peak_loads" in b:
        for column, r in b["peak_loads"].items():
            lines.append(f"{name}: {column} from its level before the wave, {r['level']:.4g}: up {r['rise']:.3g} at "
                         f"{r['t_rise']:.3g} s, down {-r['fall']:.3g} at {r['t_fall']:.3g} s"
                         + (" (N/m)" if column != "M_B" else " (N m/m)"))
    return lines


def _wave_loads_lines(name: str, b, gauges) -> list[str]:
    """A held body's wave loads against the exciting loads of potential flow."""
    lines = []
    if "wave_loads" in b:
        for column, r in b["wave_loads"].items():
            if column == "window":
                continue
            line = f"{name}: wave {column} amplitude {r['amplitude']:.3g}, phase {r['phase_periods']:+.3f} T"
            for key, what in (("potential_flow", "potential flow"), ("potential_flow_tank", "in this tank")):
                th = b.get(key, {}).get("exciting", {}).get(column)
                if th is not None:
                    line += (f"; {what} {th['amplitude']:.3g}, {th['phase_periods']:+.3f} T"
                             if th["phase_periods"] is not None else f"; {what} 0")
            lines.append(line + (" (N/m)" if column != "M_B" else " (N m/m)"))
    return lines


def _irregular_lines(name: str, b, gauges) -> list[str]:
    """Significant responses and transfer functions in an irregular sea."""
    lines = []
    if "irregular" in b:
        r = b["irregular"]
        if "note" in r:
            lines.append(f"{name}: {r['note']}")
        for dof in ("surge", "heave", "roll", "Fx", "Fy", "M_B"):
            if dof not in r:
                continue
            e = r[dof]
            scale, unit = {"roll": (1.0, "deg"), "Fx": (1.0, "N/m"), "Fy": (1.0, "N/m"),
                           "M_B": (1.0, "N m/m")}.get(dof, (1000.0, "mm"))
            line = (f"{name}: significant {dof} {e['significant_amplitude'] * scale:.3g} {unit} (twice its standard "
                    f"deviation) in H_m0 = {r['significant_height_incident'] * 1000:.3g} mm at G")
            for key, what in (("potential_flow", "potential flow"), ("potential_flow_tank", "in this tank")):
                if key in e:
                    line += f"; {what} {e[key]['significant_amplitude'] * scale:.3g} {unit}"
            lines.append(line)
            gains = ", ".join(f"{fj:.3g} Hz {g:.3g}" for fj, g in zip(r["frequencies"], e["transfer"]))
            lines.append(f"{name}: {dof} transfer function ({e['transfer_unit']}): {gains}")
    return lines


def _notes_lines(name: str, b, gauges) -> list[str]:
    """Why a section is missing (window end, encounter, waves, roll) and the moored surge decay."""
    lines = []
    if "window_end_note" in b:
        lines.append(f"{name}: {b['window_end_note']}")
    if "encounter" in b and "waves_note" not in b:
        lines.append(f"{name}: {b['encounter']['note']}")
    if "waves_note" in b:
        lines.append(f"{name}: {b['waves_note']}")
    if "roll_note" in b:
        lines.append(f"{name}: {b['roll_note']}")
    if "surge_decay" in b:
        lines += surge_decay_lines(name, b["surge_decay"])
    return lines


def _moorings_lines(name: str, b, gauges) -> list[str]:
    """Each mooring line's tension."""
    lines = []
    for j, m in b.get("moorings", {}).items():
        line = (f"{name}: mooring {j} tension mean {m['mean']:.4g} N/m, {m['min']:.4g} to {m['max']:.4g}"
                + (f", slack {m['slack_fraction']:.0%} of the record" if m["slack_fraction"] > 0 else ""))
        if "waves" in m:
            mw = m["waves"]
            line += f"; in the waves {mw['amplitude']:.3g} N/m about {mw['mean']:.4g}"
            theory = [f"{what} {mw[key]:.3g}" for key, what in (("potential_flow", "potential flow"),
                                                                ("potential_flow_tank", "in this tank"))
                      if key in mw]
            if theory:
                line += " (" + ", ".join(theory) + ")"
        lines.append(line)
    return lines


def _heave_decay_lines(name: str, b, gauges) -> list[str]:
    """The free heave's period, decay and draft against hydrostatics and potential flow."""
    lines = []
    if "heave_decay" in b:
        h = b["heave_decay"]
        if h["sinks"]:
            lines.append(f"{name}: sinks (its equilibrium draft {h['equilibrium_draft']:.3g} m exceeds its height); "
                         f"keel {h['final_keel_height'] * 1000:.3g} mm above the floor at the end")
        elif h.get("released_at_equilibrium"):
            lines.append(f"{name}: released within a quarter spacing of its floating draft, so no heave decay; it "
                         f"floats at a draft of {h['equilibrium_draft_measured']:.4g} m "
                         f"(hydrostatics {h['equilibrium_draft']:.4g})")
        elif math.isfinite(h["period"]):
            ratio = h["amplitude_ratio_per_cycle"]
            line = (f"{name}: damped heave period {h['period']:.4g} s, amplitude ratio per cycle "
                    + (f"{ratio:.3f}" if math.isfinite(ratio) else "(too few turning points)")
                    + f", from {h['initial_offset'] * 1000:+.3g} mm off "
                    f"equilibrium; settles at a draft of {h['equilibrium_draft_measured']:.4g} m "
                    f"(hydrostatics {h['equilibrium_draft']:.4g})")
            if "potential_flow" in h:
                pf = h["potential_flow"]
                line += (f" (potential flow {pf['period']:.4g} s, radiation only "
                         f"{pf['radiation_amplitude_ratio_per_cycle']:.3f})")
            lines.append(line)
        else:
            lines.append(f"{name}: free heave: too few turning points for a period (released "
                         f"{h['initial_offset'] * 1000:+.3g} mm off its equilibrium)")
    return lines


def _forced_lines(name: str, b, gauges) -> list[str]:
    """A forced motion's added inertia and damping against potential flow."""
    lines = []
    if "forced" in b:
        f = b["forced"]
        line = f"{name}: forced {f['dof']}: added inertia {f['added_inertia']:.4g}, damping {f['damping']:.4g}"
        if "potential_flow" in f:
            line += (f" (potential flow {f['potential_flow']['added_inertia']:.4g}, "
                     f"{f['potential_flow']['damping']:.4g})")
        if "note" in f:
            line += f" ({f['note']})"
        lines.append(line)
    return lines


def _waves_translation_lines(name: str, b, gauges) -> list[str]:
    """The steady surge and heave in regular waves against potential flow."""
    lines = []
    for dof, r in b.get("waves_translation", {}).items():
        pf = b.get("potential_flow", {})
        line = (f"{name}: steady {dof} amplitude {r['amplitude'] * 1000:.3g} mm (RAO {r['rao']:.3g}), "
                f"phase {r['phase_periods']:+.3f} T")
        if f"{dof}_amplitude" in pf:
            line += (f" (potential flow {pf[f'{dof}_amplitude'] * 1000:.3g} mm, "
                     f"phase {pf[f'{dof}_phase_periods']:+.3f} T")
            pt = b.get("potential_flow_tank", {})
            if f"{dof}_amplitude" in pt:
                line += (f"; in this tank {pt[f'{dof}_amplitude'] * 1000:.3g} mm, "
                         f"phase {pt[f'{dof}_phase_periods']:+.3f} T")
            line += ")"
        if "drift_per_s" in r:
            line += f"; drifting {r['drift_per_s'] * 1000:+.3g} mm/s (fitted beside it)"
        lines.append(line)
    return lines


def _waves_lines(name: str, b, gauges) -> list[str]:
    """The steady roll in regular waves against potential flow, open and in this tank."""
    lines = []
    if "waves" in b:
        w = b["waves"]
        line = f"{name}: steady roll amplitude {w['amplitude_deg']:.3g} deg, RAO {w['rao']:.3g}, M_B amplitude {w['M_B_amplitude']:.3g} N m"
        if "phase_periods" in w:
            line += f", phase {w['phase_periods']:+.3f} T against the linear incident wave at G"
        if "potential_flow" in b:
            pf = b["potential_flow"]
            line += (f" (potential flow {pf['amplitude_deg']:.3g} deg, {pf['M_B_amplitude']:.3g} N m, "
                     f"phase {pf['phase_periods']:+.3f} T; {' + '.join(pf['free'])} free)")
        lines.append(line)
        if "potential_flow_tank" in b and "amplitude_deg" in b["potential_flow_tank"]:
            pt = b["potential_flow_tank"]
            lines.append(f"{name}: potential flow in this tank (the paddle {pt['paddle_distance']:.3g} m away reflecting "
                         f"the body's waves, the far end absorbing): {pt['amplitude_deg']:.3g} deg, "
                         f"{pt['M_B_amplitude']:.3g} N m, phase {pt['phase_periods']:+.3f} T; it passes {pt['transmission']:.2f} "
                         f"of the wave ({pt['transmission_body_held']:.2f} held)")
            if pt.get("gauge_heights"):
                parts = []
                for g, h in pt["gauge_heights"].items():
                    m = (gauges.get(g) or {}).get("height")
                    parts.append(f"{g} {h * 1000:.3g} mm" + (f" (measured {m * 1000:.3g})" if m is not None
                                                              and math.isfinite(m) else ""))
                lines.append(f"{name}: wave heights in this tank by potential flow: " + ", ".join(parts))
        if "free_transient_note" in w:
            lines.append(f"{name}: {w['free_transient_note']}")
        if "free_transient" in w:
            f = w["free_transient"]
            lines.append(f"{name}: with the free roll fitted beside it: steady amplitude {f['amplitude_deg']:.3g} deg"
                         + (f", phase {f['phase_periods']:+.3f} T" if "phase_periods" in f else "")
                         + f"; free roll {f['transient_amplitude_deg']:.3g} deg at {f['window'][0]:.3g} s, period "
                         f"{f['transient_period']:.3g} s, damping ratio {f['transient_damping_ratio']:.3g}; "
                         f"{f['beats_in_window']:.2f} beats in the window, RMS residual {f['rms_residual']:.3g} deg "
                         f"(plain fit {f['rms_residual_plain']:.3g})")
        if "incident_height_measured" in w:
            pf = b.get("potential_flow", {})
            lines.append(f"{name}: measured incident wave H = {w['incident_height_measured']:.4g} m at {w['incident_gauge']}: "
                         f"RAO {w['rao_measured_wave']:.3g}" + (f", potential flow {pf['amplitude_deg_at_measured_wave']:.3g} deg at that "
                         "height" if "amplitude_deg_at_measured_wave" in pf else ""))
        elif "incident_note" in w:
            lines.append(f"{name}: {w['incident_note']}")
    return lines


_BODY_SECTIONS = (_decay_lines, _extremes_lines, _peak_loads_lines, _wave_loads_lines, _irregular_lines, _notes_lines,
                  _moorings_lines, _heave_decay_lines, _forced_lines, _waves_translation_lines, _waves_lines)


def tank_lines(r) -> list[str]:
    """A moving tank's first harmonics at the forcing period against linear theory, and its free sloshing."""
    lines = []
    periods = ", ".join(f"{T:.4g}" for T in r["natural_periods"] or [])
    lines.append(f"tank {r['motion']} at T = {r['period']:g} s; natural periods {periods} s (linear theory); "
                 f"window from {r['window'][0]:.4g} s")
    for name, g in r["gauges"].items():
        line = f"{name}: {g['amplitude'] * 1000:.4g} mm"
        if "error" in g:
            line += f" (linear theory {g['theory'] * 1000:.4g} mm, {g['error']:+.1%})"
        elif "note" in g:
            line += f" (linear theory {g['theory'] * 1000:.2g} mm: {g['note']})"
        lines.append(line)
    load = r.get("load")
    if load:
        unit = {"Fx": "N/m", "M": "N m/m"}[load["column"]]
        line = f"{load['column']}: {load['amplitude']:.4g} {unit}"
        if "theory" in load:
            line += f" (linear theory {load['theory']:.4g} {unit}, {load['error']:+.1%})"
        lines.append(line)
    if not r["gauges"] and not load:
        stops = r.get("free", {}).get("from")
        lines.append("no whole forcing period in the window: " + (
            f"the motion is ramped down from {r['window'][1]:.4g} s and stops at {stops:.4g} s"
            if stops is not None and r["window"][1] is not None and r["window"][1] <= r["window"][0]
            else "the record is too short"))
    free = r.get("free")
    if free:
        if "note" in free:
            lines.append(f"free sloshing after t = {free['from']:.4g} s: {free['note']}")
        for name, g in free["gauges"].items():
            if "period_error" in g:
                lines.append(f"{name}: free sloshing after t = {free['from']:.4g} s at T = {g['period']:.4g} s "
                             f"(first natural period {free['theory_period']:.4g} s, {g['period_error']:+.1%}), "
                             f"damping ratio {g['damping_ratio']:.3g}")
    return lines
