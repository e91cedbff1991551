"""Command line: ``taichi-mps run | check | analyze | render | sweep`` (docs/guide/outputs.md).

Exit codes: 0 completed, 2 invalid input (nothing run, nothing written), 3 diverged (outputs kept),
130 interrupted.
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

from taichi_mps import __version__
from taichi_mps.analysis.bodies import potential_flow_decay, potential_flow_response, significant_response
from taichi_mps.analysis.run import analyze_run
from taichi_mps.errors import ConfigError
from taichi_mps.expectations.bodies import body_theory
from taichi_mps.expectations.hydrostatics import default_added_mass, equilibrium_heel, hydrostatics
from taichi_mps.expectations.tank import linear_response
from taichi_mps.io.run_dir import SCENE_FILE
from taichi_mps.mps.loops import PARALLEL_THRESHOLD
from taichi_mps.mps.model import field_bytes_per_particle
from taichi_mps.mps.operators import LatticeConstants
from taichi_mps.mps.rigid_body import mooring_matrices, spec_mooring_matrices, start_body
from taichi_mps.run.simulation import Simulation, init_taichi
from taichi_mps.scene.overrides import parse_set_arguments
from taichi_mps.scene_checks.problems import load_scene, validate
from taichi_mps.scene_checks.warnings import scene_warnings
from taichi_mps.setup.particles import build_particles, lattice_geometry, particle_fill_level
from taichi_mps.sweep import run_sweep
from taichi_mps.theory.potential_flow import MODES
from taichi_mps.theory.sloshing import natural_frequencies, reference_point
from taichi_mps.theory.waves import irregular_arrival, paddle_motion, runup_amplification, synolakis_runup, wavenumber
from taichi_mps.viz.plots import plot_run
from taichi_mps.viz.render import phases_image, render_run, write_vtk

EXIT_OK, EXIT_INVALID, EXIT_DIVERGED, EXIT_INTERRUPTED = 0, 2, 3, 130


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value}: must be at least 1")
    return value


EXAMPLES = {
    "run": "examples:\n  taichi-mps run scenes/first_tank.yaml\n"
           "  taichi-mps run scenes/dam_break.yaml --set time.end=0.2 --out renders/db --overwrite\n"
           "  taichi-mps run --resume renders/first_tank --set time.end=20",
    "check": "example:\n  taichi-mps check scenes/box_in_waves.yaml --set discretisation.spacing=0.01",
    "analyze": "example:\n  taichi-mps analyze renders/first_tank --start 4",
    "sweep": "example:\n  taichi-mps sweep scenes/box_in_waves.yaml --set-range wavemaker.period=0.7:1.3:7",
    "render": "examples:\n  taichi-mps render renders/first_tank --colour-by pressure --width 640\n"
              "  taichi-mps render renders/box_in_waves --phases",
}


def _add_scene_args(p, optional: bool = False):
    if optional:
        p.add_argument("scene", nargs="?", help="scene YAML file (with --resume: the run's own scene.yaml "
                       "when left out)")
    else:
        p.add_argument("scene", help="scene YAML file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a scalar, e.g. --set discretisation.spacing=0.01 (repeatable)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="taichi-mps", description="2D modified-MPS numerical wave tank")
    parser.add_argument("--version", action="version", version=f"taichi-mps {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)

    def command(name, **kw):
        return sub.add_parser(name, epilog=EXAMPLES[name], formatter_class=argparse.RawDescriptionHelpFormatter,
                              **kw)

    run = command("run", help="run a scene")
    _add_scene_args(run, optional=True)
    run.add_argument("--out", help="run directory, empty or new (default renders/<scene name>/), e.g. --out renders/t08")
    run.add_argument("--overwrite", action="store_true",
                     help="replace the run already in --out (only a run's files are removed; anything else "
                          "there refuses it)")
    run.add_argument("--threads", type=_positive_int, help="CPU threads for Taichi (default: all cores), e.g. --threads 2")
    run.add_argument("--arch", choices=["cpu", "cuda", "vulkan"], default="cpu",
                     help="Taichi backend (default cpu; a missing GPU falls back to it, with a warning), e.g. --arch cuda")
    run.add_argument("--no-frames", action="store_true", help="no frames or video (snapshots are still saved)")
    run.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    run.add_argument("--deterministic", action="store_true",
                     help="serial loops and ordered reductions: bit-identical histories run after run")
    run.add_argument("--resume", metavar="RUN_DIR",
                     help="continue the run in RUN_DIR from its checkpoint, appending to its outputs")
    check = command("check", help="validate a scene and print derived quantities; runs nothing")
    _add_scene_args(check)
    analyze = command("analyze", help="wave analyses of a run: analysis.json and gauges_theory.png")
    analyze.add_argument("run_dir")
    analyze.add_argument("--start", type=float, help="start of the analysis window, s (default: after the ramp "
                         "and the wave's arrival at each gauge)")
    analyze.add_argument("--end", type=float, help="end of the window, s (default: the end of the record), e.g. --end 8")
    sweep = command("sweep", help="run variants of a scene through Dask and gather their analyses")
    _add_scene_args(sweep)
    sweep.add_argument("--set-range", required=True, metavar="KEY=START:STOP:COUNT",
                       help="the swept key, e.g. wavemaker.period=0.7:1.3:7 (or KEY=V1,V2,...)")
    sweep.add_argument("--out", help="sweep directory (default renders/<scene name>_sweep/)")
    sweep.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler (default: a local cluster), "
                       "e.g. --scheduler tcp://127.0.0.1:8786")
    sweep.add_argument("--threads", type=_positive_int, default=1, help="Taichi threads per variant (default 1)")
    sweep.add_argument("--workers", type=_positive_int,
                       help="local workers (default: cores // threads; with a GPU --arch, the GPUs: default 1)")
    sweep.add_argument("--arch", choices=["cpu", "cuda", "vulkan"], default="cpu",
                       help="every variant's Taichi backend (default cpu); a GPU variant holds a Dask resource GPU")
    sweep.add_argument("--resume", action="store_true", help="continue interrupted variants from their checkpoints")
    render = command("render", help="re-render frames, video and plots of a run from its snapshots")
    render.add_argument("run_dir")
    render.add_argument("--colour-by", "--color-by", dest="colour_by", choices=["speed", "pressure", "vorticity"],
                        default="speed", help="the fluid's colour (default speed), e.g. --colour-by pressure")
    render.add_argument("--width", type=int, help="frame width in pixels (default: the scene's)")
    render.add_argument("--range", nargs=2, type=float, metavar=("LO", "HI"),
                        help="a fixed colour range (default: widened frame by frame), e.g. --range 0 0.3")
    render.add_argument("--vtk", action="store_true", help="also write ParaView files vtk/particles_*.vtu (meshio)")
    render.add_argument("--phases", action="store_true", help="only the phase image phases.png (the paper's Fig. 8)")
    render.add_argument("--period", type=float, help="phases: the period T (default: the wave period)")
    render.add_argument("--t0", type=float, help="phases: the first instant (default: a roll up-crossing)")
    render.add_argument("--body", help="phases: the body to zoom on (default: the first)")
    return parser


def _load(args):
    return load_scene(args.scene, parse_set_arguments(args.overrides))


def _check_tank_motion(scene) -> None:
    """``check`` on a moving tank: the motion, the natural sloshing periods and linear theory's response."""

    m = scene.tank.motion
    unit = "m" if m.type == "sway" else "deg"
    origin = reference_point(scene)
    print(f"  tank motion      {m.type} of {m.amplitude:g} {unit} at T = {m.period:g} s, ramped over "
          f"{m.ramp_periods:g} periods" + (f", about ({origin[0]:g}, {origin[1]:g}) m" if m.type == "roll" else "")
          + "; the fluid is solved in the tank's frame")
    if scene.water.depth is None:
        return
    w = natural_frequencies(scene.tank.length, scene.water.depth, 3, scene.physics.gravity)
    periods = ", ".join(f"{2 * math.pi / x:.4g}" for x in w)
    print(f"  sloshing         natural periods {periods} s (linear theory); forcing at "
          f"{m.period * w[0] / (2 * math.pi):.3g} T1")
    theory = linear_response(scene)
    if m.type == "sway":
        print(f"                   linear theory: wall elevation {theory['wall_elevation'] * 1000:.4g} mm, fluid's "
              f"force on the tank {theory['force']:.4g} N/m (signed, in phase with the sway)")
    else:
        print(f"                   linear theory: wall elevation {theory['wall_elevation'] * 1000:.4g} mm in the tank, "
              f"fluid's moment {theory['moment']:.4g} N m/m ({theory['moment'] / theory['static_moment']:.3g} x "
              f"the quasi-static {theory['static_moment']:.4g}; signed, in phase with the roll)")


def cmd_check(args) -> int:

    scene = _load(args)
    particles = build_particles(scene)
    c = particles.count
    cell = lattice_geometry(scene)
    k = LatticeConstants.compute(scene.spacing, scene.discretisation.re_ratio, cell=cell)
    dp, dt = scene.spacing, scene.time.dt
    steps = int(round(scene.time.end / dt))
    print(f"scene {scene.name}: valid")
    print(f"  particles        fluid {c['fluid']}, wall {c['wall']}, dummy {c['dummy']}, total {c['total']}")
    print(f"  spacing          {dp} m, cutoff radius {scene.cutoff_radius:.4g} m, n0 = {k.n0:.5g}")
    fill = particle_fill_level(scene, particles)
    if fill is not None and scene.bodies:
        print(f"  still level      {fill['level']:.5g} m as the particles fill it ({fill['offset'] * 1000:+.3g} mm "
              f"against water.depth: the sites cleared round the bodies and under a beach are whole ones)")
    if cell is not None:
        print(f"  lattice          hexagonal: {cell[0] * dp:.5g} m along a row, rows {cell[1] * dp:.5g} m apart "
              f"({cell[0] * cell[1]:.4f} dp^2 a particle)")
    if scene.time.adaptive:
        t = scene.time
        print(f"  adaptive step    dt <= {dt} s at Courant {t.courant} (at least {steps} steps to t = {t.end} s), "
              f"stops below {t.smallest_step:.3g} s")
    else:
        print(f"  steps            {steps} of dt = {dt} s to t = {scene.time.end} s")
    if scene.water.depth is not None:
        c0 = math.sqrt(scene.physics.gravity * scene.water.depth)
        print(f"  Courant (sqrt(gh)) {c0 * dt / dp:.3g}  (long-wave speed {c0:.3g} m/s)")
    print(f"  viscous number   {scene.physics.viscosity * dt / dp**2:.3g}")
    if scene.wavemaker is not None and scene.wavemaker.wave == "solitary":

        w = scene.wavemaker
        p = paddle_motion(scene)
        print(f"  solitary wave    H = {w.height} m, H/h = {w.height / scene.water.depth:.3g}, c = {p.celerity:.4g} m/s, "
              f"kappa = {p.kappa:.4g} 1/m (sech^2 width 3.8/kappa = {3.8 / p.kappa:.3g} m), H/dp = {w.height / dp:.3g}")
        print(f"  piston stroke    S = {p.stroke * 1000:.4g} mm over {p.duration:.3g} s (Goring); the crest passes "
              f"x = 0 at {p.crest_time:.3g} s")
        if scene.beach is not None:
            law = synolakis_runup(w.height, scene.water.depth, scene.beach.slope)
            print(f"  runup            Synolakis R = {law['runup'] * 1000:.3g} mm on the 1:{1 / scene.beach.slope:.3g} "
                  f"beach (R/h = 2.831 sqrt(cot b) (H/h)^1.25; non-breaking below H/h = "
                  f"{law['breaking_limit_height_ratio']:.3g}); the crest reaches its toe at "
                  f"{p.arrival(scene.beach.start):.3g} s")
    elif scene.wavemaker is not None and scene.wavemaker.wave == "irregular":

        w = scene.wavemaker
        p = paddle_motion(scene)
        wl = 2 * math.pi / p.k
        shortest = 2 * math.pi / float(p.wavenumbers[-1])
        print(f"  irregular sea    JONSWAP H_m0 = {w.height} m, T_p = {w.period} s, gamma = {w.gamma:g}; L_p = {wl:.4g} m, "
              f"kh_p = {p.kh:.3g}, H_m0/L_p = {w.height / wl:.3g}, H_m0/dp = {w.height / dp:.3g}")
        print(f"  components       {w.components} at f = {p.frequencies[0]:.4g}-{p.frequencies[-1]:.4g} Hz "
              f"({w.band[0]:g}-{w.band[1]:g} f_p, every {p.df:.4g} Hz), seed {w.seed}; the motion repeats every "
              f"{p.repeat_period:.4g} s; the shortest waves {shortest:.3g} m ({shortest / dp:.3g} spacings)")
        print(f"  {w.type + ' stroke':17s}{p.retreat * 1000:.4g} mm back to {p.advance * 1000:.4g} mm forward at the still water "
              f"level (the furthest over a repeat period)")
        far = [g for g in scene.gauges if g.type == "elevation" and g.x is not None]
        if far:
            g = max(far, key=lambda g: g.x)
            print(f"  record           the sea is established at x = {g.x:g} m ({g.name}) from about "
                  f"{irregular_arrival(p, g.x):.3g} s: {(scene.time.end - irregular_arrival(p, g.x)) / w.period:.3g} "
                  f"peak periods to t = {scene.time.end:g} s")
    elif scene.wavemaker is not None and scene.incident_waves is None:
        w = scene.wavemaker
        p = paddle_motion(scene)
        print(f"  absorbing paddle no wave made (height 0); its gains set at T = {w.period} s (kh = {p.kh:.3g}, "
              f"L = {2 * math.pi / p.k:.4g} m)")
    elif scene.wavemaker is not None:

        w = scene.wavemaker
        p = paddle_motion(scene)
        wl = 2 * math.pi / p.k
        print(f"  wave             T = {w.period} s, H = {w.height} m, L = {wl:.4g} m, kh = {p.kh:.3g}, "
              f"H/L = {w.height / wl:.3g}, H/dp = {w.height / dp:.3g}, L/dp = {wl / dp:.0f}")
        if w.type == "flap":
            print(f"  flap stroke      S = {p.stroke * 1000:.3f} mm at the still water level (Biesel H/S = "
                  f"{w.height / p.stroke:.4f}; hinge {w.hinge_height} m above the bottom, "
                  f"{math.degrees(math.atan(0.5 * p.stroke / (scene.water.depth - w.hinge_height))):.3g} deg each way)")
        else:
            print(f"  piston stroke    S = {p.stroke * 1000:.3f} mm (Biesel H/S = {w.height / p.stroke:.4f})")
        if scene.beach is not None and any(g.type == "runup" for g in scene.gauges):

            b, h, g = scene.beach, scene.water.depth, scene.physics.gravity
            ratio = runup_amplification(p.omega, h, b.slope, g)
            runup = ratio * 0.5 * w.height
            print(f"  runup            still shoreline x = {b.start + h / b.slope:.4g} m; linear shallow-water "
                  f"theory (Keller & Keller) R/a = {ratio:.3g}, R = {runup * 1000:.3g} mm for the target wave; "
                  f"breaking parameter R w^2 / (g slope^2) = {runup * p.omega ** 2 / (g * b.slope ** 2):.3g} "
                  "(the theory needs it below 1 and kh small)")
    if scene.tank.motion is not None:
        _check_tank_motion(scene)
    if scene.bodies:

        for b, (lo, hi) in zip(scene.bodies, particles.body_ranges):
            am = b.added_mass if b.added_mass is not None else default_added_mass(b, scene)
            print(f"  body {b.name:11s} {hi - lo} particles, mass {b.body_mass:.4g} kg/m, inertia {b.body_inertia:.4g} "
                  f"kg m^2 about G, free {b.free or 'none'}" + (f", forced {b.motion.dof}" if b.motion else ""))
            h = hydrostatics(b, scene) if scene.water.depth is not None else {}
            if h:
                where = "floating upright" if h["draft_from"] == "equilibrium" else "upright as placed"
                top = b.keel + b.extent[1]
                if h["draft"] >= b.extent[1] and top < scene.water.depth:
                    where += f", submerged ({scene.water.depth - top:.3g} m under the still level)"
                if h["draft"] <= 0.0:
                    print(f"                   upright as placed, clear of the water (keel {b.keel - scene.water.depth:.3g} m "
                          f"above the still level): no buoyancy (weight {b.body_mass * scene.physics.gravity:.4g} N/m)")
                else:
                    print(f"                   {where}: draft {h['draft']:.4g} m, buoyancy {h['buoyancy']:.4g} N/m "
                          f"(weight {b.body_mass * scene.physics.gravity:.4g}), GM {h['GM']:.4g} m, C44 {h['C44']:.4g} N m/rad")
                if "roll" in b.free and b.motion is None:

                    heel = equilibrium_heel(b, scene)
                    if not math.isfinite(heel):
                        print("                   no balanced heel within 80 deg with G in place: it capsizes")
                    elif heel != 0.0:
                        about = ("in waves the roll swings about it" if scene.wavemaker is not None
                                 else "the decay analysis measures about it")
                        print(f"                   balanced heel {math.degrees(heel):.3g} deg with G in place (G is not "
                              f"over the centre of buoyancy upright); {about}")
            print(f"                   coupling added-mass estimates (surge, heave, roll) "
                  f"{', '.join(f'{v:.3g}' for v in am)}")
            for line in _mooring_lines(b, scene, h):
                print(f"                   {line}")
            for line in _potential_flow_preview(b, scene, h):
                print(f"                   {line}")
    lattice = LatticeConstants.compute(scene.spacing, scene.discretisation.re_ratio, cell=lattice_geometry(scene))
    per = field_bytes_per_particle(lattice.neighbours)      # the model's list sizes (MPSModel.max_neighbours)
    print(f"  field memory     {c['total'] * per / 1e6:.1f} MB ({per} bytes per particle), plus Taichi's start-up")
    per_step = estimated_step_seconds(c["total"], scene.solver.preconditioner)
    print(f"  run time (rough) {per_step:.3g} s a step, {per_step * steps / 3600:.3g} h in all on 2 cores "
          f"({scene.solver.preconditioner}; from the benchmarks on 2-core hosts; within a factor of two)")
    for w in scene_warnings(scene):
        print(f"  warning: {w}")
    return EXIT_OK


def _mooring_lines(body, scene, hydrostatics: dict) -> list[str]:
    """``check``'s lines for a body's moorings: each line's length, rest length and tension at the start,
    the linearised stiffness they give (surge, heave, roll about G, at the start pose) and, with heave
    free, how far their pull sinks the body (``hydrostatics``: the body's, empty without water)."""
    if not body.moorings:
        return []

    rigid = start_body(body, scene)
    out = []
    for j, (spec, line) in enumerate(zip(body.moorings, rigid.mooring_lines())):
        if spec.type == "catenary":
            fx, fy = line["force"]
            out.append(f"mooring {j} (catenary): anchor ({spec.anchor[0]:g}, {spec.anchor[1]:g}){' on the seabed' if spec.seabed else ''}, "
                       f"chord {line['length']:.4g} m, line {spec.length:g} m of {spec.weight:g} N/m, EA "
                       f"{spec.axial_stiffness:g} N; tension at the start {line['tension']:.4g} N/m (H {abs(fx):.4g}, "
                       f"V {-fy:.4g})")
            continue
        kind = "spring" if spec.compression else "line"
        out.append(f"mooring {j} ({kind}): anchor ({spec.anchor[0]:g}, {spec.anchor[1]:g}), length "
                   f"{line['length']:.4g} m (rest {rigid.mooring_rest_lengths[j]:.4g}), tension at the start "
                   f"{line['tension']:.4g} N/m, stiffness {spec.stiffness:g} N/m")
    K, _ = mooring_matrices(rigid)
    pull = rigid.mooring_force()
    out.append(f"moorings' stiffness at the start: surge {K[0, 0]:.4g} N/m, heave {K[1, 1]:.4g} N/m, roll "
               f"{K[2, 2]:.4g} N m/rad; their pull {', '.join(f'{v:.3g}' for v in pull)} "
               "(Fx N/m, Fy N/m, M N m/m)")
    if "heave" in body.free and body.motion is None and abs(pull[1]) > 0.0:
        breadth = hydrostatics.get("waterline", 0.0)
        if breadth > 0.0:
            sink = -pull[1] / (scene.physics.density * scene.physics.gravity * breadth + K[1, 1])
            out.append(f"with the moorings' vertical pull it settles about {abs(sink) * 1e3:.3g} mm "
                       f"{'deeper' if sink > 0 else 'higher'} than it floats free (Fy / (rho g B + K_heave), B "
                       f"the waterline's breadth {breadth:.4g} m), and heaves about that at the start")
    return out


#: A roll the linear theory puts above this is flagged in ``check``: the wall-sided moment differs from
#: C44 theta by 1.9 % at 10 deg for the paper's box (BM tan^2 / 2 against GM), and the deck edge or the
#: keel corner of a box with its freeboard and draft meets the water at 18 deg.
LINEAR_ROLL_LIMIT_DEG = 10.0


def _potential_flow_preview(body, scene, hydro: dict) -> list[str]:
    """What linear potential flow expects of the body: its natural heave period (heave free), its natural
    roll period (G held; where it has a roll stiffness) and, in the scene's waves, the amplitudes of its
    free degrees of freedom, or held the wave loads on it, in open water and in this tank."""

    box = body_theory(body, scene)
    if box is None or not hydro:
        return []
    lines = []
    mooring = None
    if body.moorings:

        mooring = spec_mooring_matrices(body, scene)
        if "surge" in body.free and body.motion is None and mooring[0][0, 0] > 0:
            surge = potential_flow_decay(box, mooring[0][0, 0], body.body_mass, dof="surge",
                                         extra_damping=mooring[1][0, 0])
            lines.append(f"potential flow: natural surge period on the moorings {surge['period']:.4g} s (a11 "
                         f"{surge['added_inertia']:.4g} kg/m; surge alone), radiation"
                         + (" and mooring" if mooring[1][0, 0] > 0 else "") + "-only amplitude ratio "
                         f"{surge['radiation_amplitude_ratio_per_cycle']:.3f} a cycle")
    if "heave" in body.free and body.motion is None:
        stiffness = scene.physics.density * scene.physics.gravity * hydro["waterline"]
        heave = potential_flow_decay(box, stiffness, body.body_mass, dof="heave")
        lines.append(f"potential flow: natural heave period {heave['period']:.4g} s (a33 {heave['added_inertia']:.4g} "
                     f"kg/m), radiation-only amplitude ratio {heave['radiation_amplitude_ratio_per_cycle']:.3f} a cycle")
    rolls = hydro["C44"] > 1e-9 * hydro["buoyancy"] * max(body.extent)    # not a circle with G at its centre
    if rolls:
        decay = potential_flow_decay(box, hydro["C44"], body.body_inertia)
        lines.append(f"potential flow: natural roll period {decay['period']:.4g} s (G held; a44 {decay['a44']:.4g} "
                     f"kg m^2), radiation-only amplitude ratio {decay['radiation_amplitude_ratio_per_cycle']:.3f} a cycle")
    w = scene.incident_waves
    if w is not None and w.wave == "regular" and body.free and body.motion is None:
        omega = 2 * math.pi / w.period
        xi = potential_flow_response(box, omega, body.free, body.body_mass, body.body_inertia, hydro["C44"],
                                     0.5 * w.height, mooring=mooring)
        parts = [f"{dof} {abs(v) * 1000:.3g} mm" if dof != "roll" else f"roll {math.degrees(abs(v)):.3g} deg"
                 for dof, v in xi.items()]
        k = wavenumber(w.period, scene.water.depth, scene.physics.gravity)
        if "roll" in xi:
            parts.append(f"roll RAO {abs(xi['roll']) / (k * 0.5 * w.height):.3g}")
        lines.append("potential flow in these waves: " + ", ".join(parts))
        if "roll" in xi and math.degrees(abs(xi["roll"])) > LINEAR_ROLL_LIMIT_DEG:
            ratio = w.period / decay["period"] if rolls else math.nan
            near = (f"; the wave period is {ratio:.2f} of the natural roll period: near resonance the damping sets "
                    "the roll, and with radiation damping alone the theory overstates it" if 0.8 <= ratio <= 1.25 else "")
            lines.append(f"  (over {LINEAR_ROLL_LIMIT_DEG:g} deg: beyond the small angles linear theory is for{near})")
        tank = body_theory(body, scene, tank=True)
        if tank is not None:
            xi = potential_flow_response(tank, omega, body.free, body.body_mass, body.body_inertia, hydro["C44"],
                                         0.5 * w.height, mooring=mooring)
            parts = [f"{dof} {abs(v) * 1000:.3g} mm" if dof != "roll" else f"roll {math.degrees(abs(v)):.3g} deg"
                     for dof, v in xi.items()]
            lines.append(f"  in this tank (the paddle {tank.paddle_distance:.3g} m away reflects the body's waves): "
                         + ", ".join(parts))
    elif w is not None and w.wave == "irregular" and body.free and body.motion is None:

        motion = paddle_motion(scene)
        for label, theory in (("potential flow in this sea: significant", box),
                              ("  in this tank", body_theory(body, scene, tank=True))):
            if theory is None:
                continue
            sig = significant_response(theory, motion, body.free, body.body_mass, body.body_inertia, hydro["C44"],
                                       mooring=mooring)
            lines.append(f"{label} " + ", ".join(f"roll {v:.3g} deg" if dof == "roll" else f"{dof} {v * 1000:.3g} mm"
                                                 for dof, v in sig.items())
                         + (" (twice the standard deviation, over the band)" if theory is box else ""))
    elif w is not None and w.wave == "regular" and not body.free and body.motion is None:

        omega = 2 * math.pi / w.period
        for label, theory in (("potential flow, held in these waves", box),
                              ("  in this tank", body_theory(body, scene, tank=True))):
            if theory is None:
                continue
            x = theory.coefficients(omega).exciting * 0.5 * w.height
            lines.append(f"{label}: wave loads Fx {abs(x[MODES.index('surge')]):.3g} N/m, Fy "
                         f"{abs(x[MODES.index('heave')]):.3g} N/m, M_B {abs(x[MODES.index('roll')]):.3g} N m/m")
    elif w is None and body.free and body.motion is None and "roll" in body.free and rolls:
        tank = body_theory(body, scene, tank=True)
        if tank is not None:
            d = potential_flow_decay(tank, hydro["C44"], body.body_inertia)
            lines.append(f"  beside the tank's left wall ({tank.paddle_distance:.3g} m away): natural roll period "
                         f"{d['period']:.4g} s, radiation-only amplitude ratio "
                         f"{d['radiation_amplitude_ratio_per_cycle']:.3f} a cycle")
    if scene.wavemaker is not None and scene.wavemaker.absorption and lines:
        far_end = scene.beach is not None or any(sp.side == "right" for sp in scene.sponges)
        lines.append("  the paddle absorbs what the body sends back (wavemaker.absorption): "
                     + ("open water's theory is this tank's" if far_end else
                        "but the far end reflects (no beach, no right sponge), which none of these theories has"))
    return lines


def estimated_step_seconds(particles: int, preconditioner: str) -> float:
    """Rough wall time of one step on 2 CPU cores: ``t = c N`` for multigrid (its iteration count hardly
    grows with N), ``t = c' N 1.5 sqrt(N)`` for Jacobi (about ``1.5 sqrt(N)`` warm-started iterations).

    The constants are fitted to ``bench/step.py`` (parallel) and ``bench/small_scene.py`` (serial); their
    measurements, with host and commit, are in docs/performance.md."""

    n = particles
    if preconditioner == "multigrid":
        return (1.7e-6 if n >= PARALLEL_THRESHOLD else 1.0e-6) * n
    return 1.4e-8 * n * 1.5 * math.sqrt(n)


def cmd_run(args) -> int:
    if args.resume:
        out = Path(args.resume)
        if args.out is not None and Path(args.out).resolve() != out.resolve():
            raise ConfigError([("--out", args.out, f"not used with --resume: the run continues in {out}")],
                              subject="command line")
        if args.overwrite:
            raise ConfigError([("--overwrite", True, "not used with --resume, which continues the run")],
                              subject="command line")
        saved = out / SCENE_FILE
        if args.scene is None and not saved.is_file():
            raise ConfigError([("--resume", str(out), f"no {SCENE_FILE} there to resume from: give the scene "
                                "file as well")], subject="command line")
        scene = load_scene(args.scene or saved, parse_set_arguments(args.overrides))
    else:
        if args.scene is None:
            raise ConfigError([("scene", None, "a scene file is needed (or --resume RUN_DIR)")],
                              subject="command line")
        scene = _load(args)
        out = Path(args.out) if args.out else Path("renders") / scene.name
    sim = Simulation(scene, out_dir=out, arch=args.arch, threads=args.threads, echo=not args.quiet,
                     deterministic=args.deterministic, resume=bool(args.resume), frames=not args.no_frames,
                     overwrite=args.overwrite)
    try:
        status = sim.run()
        if status == "completed":
            sim.write_checkpoint()          # so that --resume RUN_DIR --set time.end=... can extend it
        sim.finish()
    finally:
        sim.close()
    print(f"{status}: t = {sim.time:.4g} s, {sim.steps} steps, outputs in {out}", file=sys.stderr)
    if status == "completed" and sim.analysis is not None:
        print(f"result (taichi-mps analyze {out} gives the same, analysis.json the detail):")
        _print_analysis(sim.analysis)
    if status == "diverged":
        print(f"diagnosis: {sim.diagnosis}", file=sys.stderr)
        return EXIT_DIVERGED
    if status == "interrupted":
        return EXIT_INTERRUPTED
    return EXIT_OK


def cmd_render(args) -> int:


    run_dir = Path(args.run_dir)
    summary = run_dir / "summary.json"
    if not summary.is_file():
        raise ConfigError([("run_dir", str(run_dir), "not a run directory (no summary.json)")], subject="run directory")
    if args.range and not (math.isfinite(args.range[0]) and math.isfinite(args.range[1])
                           and args.range[0] < args.range[1]):
        raise ConfigError([("--range", list(args.range), "needs finite LO < HI")])
    if args.width is not None and args.width < 1:
        raise ConfigError([("--width", args.width, "must be a positive number of pixels")])
    scene = validate(json.loads(summary.read_text())["parameters"])
    init_taichi("cpu")

    try:
        if args.phases:
            path = phases_image(run_dir, scene, args.period, args.t0, args.body,
                                args.colour_by if args.colour_by != "speed" else "pressure", args.width or 640)
            print(f"phase image {path}")
            return EXIT_OK
        result = render_run(run_dir, scene, args.colour_by, args.width, tuple(args.range) if args.range else None)
        if args.vtk:
            files = write_vtk(run_dir, scene)
            print(f"wrote {len(files)} VTK files under {run_dir / 'vtk'}")
    except (FileNotFoundError, ValueError) as exc:
        raise ConfigError([("run_dir", str(run_dir), str(exc))]) from None
    except ImportError as exc:
        raise ConfigError([("--vtk", True, str(exc))]) from None
    plot_run(run_dir, scene)
    print(f"rendered {result['frames']} frames; video {result['video']}")
    return EXIT_OK


def _check_window(run_dir: Path, start, end):
    """``--start`` / ``--end`` inside the record of ``gauges.csv`` (else exit 2, analysis.json untouched)."""
    with open(run_dir / "gauges.csv", newline="") as f:
        times = [float(row[0]) for row in csv.reader(f) if row and row[0] != "t"]
    t_end = times[-1] if times else 0.0
    if start is not None and start >= t_end:
        raise ConfigError([("--start", start, f"at or past the end of the record (t = {t_end:g} s)")],
                          subject="command line")
    if end is not None and start is not None and end <= start:
        raise ConfigError([("--end", end, f"must be after --start = {start:g} s")], subject="command line")


def cmd_analyze(args) -> int:


    run_dir = Path(args.run_dir)
    summary = run_dir / "summary.json"
    if not summary.is_file():
        raise ConfigError([("run_dir", str(run_dir), "not a run directory (no summary.json)")], subject="run directory")
    scene = validate(json.loads(summary.read_text())["parameters"])
    _check_window(run_dir, args.start, args.end)
    _print_analysis(analyze_run(run_dir, scene, args.start, args.end))
    return EXIT_OK


def _print_analysis(result) -> None:
    """What ``analyze`` prints of an analysis: its report lines (the analysis formats them)."""
    for line in result.report_lines():
        print(line)


def cmd_sweep(args) -> int:
    try:
        import dask.distributed  # noqa: F401, PLC0415
    except ImportError:
        print("error: sweep needs Dask: pip install 'taichi_mps[sweep]'", file=sys.stderr)
        return EXIT_INVALID
    result = run_sweep(args.scene, args.set_range, parse_set_arguments(args.overrides), args.out, args.scheduler,
                       args.threads, args.workers, args.resume, arch=args.arch)
    failed = [v for v in result["variants"] if v["status"] != "completed"]
    print(f"sweep of {result['key']}: {len(result['variants']) - len(failed)} of {len(result['variants'])} completed")
    return EXIT_OK if not failed else EXIT_DIVERGED


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        if args.command == "check":
            return cmd_check(args)
        if args.command == "render":
            return cmd_render(args)
        if args.command == "analyze":
            return cmd_analyze(args)
        if args.command == "sweep":
            return cmd_sweep(args)
        return cmd_run(args)
    except ConfigError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INVALID


if __name__ == "__main__":
    sys.exit(main())
