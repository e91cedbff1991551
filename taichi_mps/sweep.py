"""Parameter sweeps: ``taichi-mps sweep SCENE --set-range key=a:b:n`` (issue: roll RAO curves).

Each variant is one ``taichi-mps run`` in a subprocess (its own Taichi runtime and run directory
``OUT/<key>=<value>/``), submitted to a Dask ``distributed`` cluster: a ``LocalCluster`` sized to the
cores by default (``cores // threads`` workers of one thread each, every run using ``threads`` Taichi
threads), or the scheduler at ``--scheduler ADDRESS`` with no other change; the workers there need this
package and the scene file's path.  Without ``--resume`` every variant runs afresh (replacing what its
directory held); with ``--resume`` a variant whose run directory holds a run of the same resolved scene
is reused when it completed and continued from its checkpoint when it did not, and any other is run
afresh.  At the end every run is
analysed (``analyze``) and the results gathered into ``sweep.json``, ``sweep.csv`` and, for bodies in
waves, ``rao_<body>.png`` against the potential-flow RAO.
"""
from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Optional

import numpy as np

from taichi_mps.analysis.bodies import LOADS, potential_flow_response, potential_flow_roll_amplitude
from taichi_mps.analysis.run import analyze_run
from taichi_mps.errors import ConfigError
from taichi_mps.expectations.bodies import body_theory
from taichi_mps.expectations.hydrostatics import hydrostatics
from taichi_mps.io.files import write_json_atomic
from taichi_mps.mps.rigid_body import spec_mooring_matrices
from taichi_mps.scene_checks.problems import load_scene
from taichi_mps.theory.potential_flow import MODES
from taichi_mps.theory.waves import wavenumber


def parse_range(text: str) -> tuple[str, list[float]]:
    """``key=a:b:n`` -> (key, n values from a to b inclusive); ``key=v1,v2,...`` -> the list."""
    if "=" not in text:
        raise ConfigError([("--set-range", text, "expected KEY=START:STOP:COUNT or KEY=V1,V2,...")])
    key, spec = text.split("=", 1)
    key = key.strip()
    try:
        if ":" in spec:
            a, b, n = spec.split(":")
            n = int(n)
            if n < 1:
                raise ValueError
            values = list(np.linspace(float(a), float(b), n)) if n > 1 else [float(a)]
        else:
            values = [float(v) for v in spec.split(",") if v.strip()]
    except ValueError:
        raise ConfigError([("--set-range", text, "expected KEY=START:STOP:COUNT (COUNT >= 1) or KEY=V1,V2,...")]) from None
    if not values:
        raise ConfigError([("--set-range", text, "no values")])
    return key, [round(float(v), 12) for v in values]


def variant_name(key: str, value: float) -> str:
    return f"{key.replace('[', '_').replace(']', '')}={value:.6g}"


def variant_scenes(scene_path: str, key: str, values: list[float], overrides: dict) -> dict:
    """Each variant's resolved scene, validated as it will run (the swept value replacing the scene's own,
    which is not validated alone); a ConfigError names the variant."""
    scenes = {}
    for v in values:
        try:
            scenes[v] = load_scene(scene_path, {**overrides, key: v})
        except ConfigError as exc:
            raise ConfigError([(f"{k} (the variant {key} = {v:.6g})", value, msg)
                               for k, value, msg in exc.problems]) from None
    return scenes


def _previous_run(out: Path, parameters: dict) -> Optional[str]:
    """The status of the run in ``out`` if it is of the scene ``parameters`` (resolved, as summary.json
    keeps them; ``time.end`` and ``output`` may differ), else None."""
    try:
        summary = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    old = dict(summary.get("parameters") or {})
    new = dict(parameters)
    for d in (old, new):
        d.pop("output", None)
        d["time"] = {k: v for k, v in (d.get("time") or {}).items() if k != "end"}
    return summary.get("status") if old == new else None


def _run_variant(scene_path: str, overrides: dict, out_dir: str, threads: int, resume: bool,
                 parameters: Optional[dict] = None, arch: str = "cpu") -> dict:
    """One variant (runs on a Dask worker): with ``resume``, reuse a completed run of the same resolved
    scene (``parameters``) and continue an unfinished one; otherwise run afresh."""
    out = Path(out_dir)
    previous = _previous_run(out, parameters) if resume and parameters is not None else None
    if previous == "completed":
        return {"run_dir": out_dir, "status": "completed", "skipped": True}
    cmd = [sys.executable, "-m", "taichi_mps", "run", scene_path, "--no-frames", "--quiet", "--threads", str(threads),
           "--arch", arch]
    for k, v in overrides.items():
        cmd += ["--set", f"{k}={v}"]
    if previous is not None and (out / "checkpoints" / "latest.npz").is_file():
        cmd += ["--resume", out_dir]
    else:
        cmd += ["--out", out_dir, "--overwrite"]
    # BLAS gets the variant's cores too: OpenBLAS's idle threads spin, and beside the other variants'
    # kernels that spin takes their cores (the test suite's two workers: a plot 3.7 s alone, 25 s beside)
    env = {**os.environ}
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        env.setdefault(var, str(threads))
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    status = {0: "completed", 3: "diverged", 130: "interrupted"}.get(proc.returncode, f"failed ({proc.returncode})")
    return {"run_dir": out_dir, "status": status, "skipped": False, "stderr_tail": proc.stderr[-2000:]}


def run_sweep(scene_path: str | Path, set_range: str, overrides: Optional[dict] = None, out: Optional[Path] = None,
              scheduler: Optional[str] = None, threads: int = 1, workers: Optional[int] = None,
              resume: bool = False, echo: bool = True, arch: str = "cpu") -> dict:
    """Run every variant of ``set_range`` (with the fixed ``overrides``) and gather the analyses.

    ``arch``: every variant's backend. On a GPU backend each variant holds one Dask resource ``GPU``: a
    local cluster gets one worker with one GPU unless ``workers`` says how many GPUs there are, and the
    workers of a ``scheduler`` must be started with ``--resources GPU=1`` for each GPU they own."""
    overrides = dict(overrides or {})
    key, values = parse_range(set_range)
    scene_path = str(Path(scene_path).resolve())
    scenes = variant_scenes(scene_path, key, values, overrides)    # before anything runs
    base = scenes[values[0]]
    out = Path(out) if out else Path("renders") / f"{base.name}_sweep"
    out.mkdir(parents=True, exist_ok=True)
    variants = [(v, str((out / variant_name(key, v)).resolve())) for v in values]

    from dask.distributed import Client, LocalCluster, as_completed  # noqa: PLC0415

    on_gpu = arch != "cpu"
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        if on_gpu:
            n, extra = workers or 1, {"resources": {"GPU": 1}}
        else:
            n, extra = workers or max(1, (os.cpu_count() or 1) // max(1, threads)), {}
        cluster = LocalCluster(n_workers=min(n, len(values)), threads_per_worker=1, processes=True,
                               dashboard_address=None, **extra)
        client = Client(cluster)
    try:
        futures = {client.submit(_run_variant, scene_path, {**overrides, key: v}, d, threads, resume,
                                 scenes[v].model_dump(mode="json"), arch, key=f"variant-{variant_name(key, v)}",
                                 pure=False, resources={"GPU": 1} if on_gpu else None): (v, d)
                   for v, d in variants}
        if echo:
            print(f"sweep of {key}: {len(values)} variants on {len(client.scheduler_info()['workers'])} workers",
                  file=sys.stderr, flush=True)
        done = {}
        for k, fut in enumerate(as_completed(futures), 1):       # progress as each variant ends
            v, d = futures[fut]
            r = done[v] = fut.result()
            if echo:
                print(f"[{k}/{len(values)}] {key} = {v:.6g}: {r['status']}"
                      f"{' (reused: --resume, the same scene)' if r.get('skipped') else ''} -> {d}",
                      file=sys.stderr, flush=True)
        outcomes = [done[v] for v, _ in variants]
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return gather(out, scene_path, key, values, overrides, outcomes)


def gather(out: Path, scene_path: str, key: str, values: list[float], overrides: dict, outcomes: list[dict]) -> dict:

    rows = []
    for v, r in zip(values, outcomes):
        row = {"value": v, "status": r["status"], "run_dir": r["run_dir"]}
        if r["status"] == "completed":
            scene = load_scene(scene_path, {**overrides, key: v})
            try:
                result = analyze_run(r["run_dir"], scene)
            except Exception as exc:          # an analysis failure must not lose the other variants
                row["analysis_error"] = str(exc)
                result = None
            if result is not None:
                row.update(result.headline_values())
        rows.append(row)
    summary = {"scene": scene_path, "key": key, "values": values, "overrides": overrides, "variants": rows}
    write_json_atomic(out / "sweep.json", summary)
    columns = list(dict.fromkeys(k for row in rows for k in row))
    tmp = out / "sweep.csv.tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.DictWriter(f, columns)
        w.writeheader()
        w.writerows(rows)
    os.replace(tmp, out / "sweep.csv")
    _plot_rao(out, key, rows, scene_path, overrides)
    _plot_translation_rao(out, key, rows, scene_path, overrides)
    _plot_solitary_runup(out, key, rows)
    _plot_wave_loads(out, key, rows, scene_path, overrides)
    return summary


def _plot_wave_loads(out: Path, key: str, rows: list[dict], scene_path: str, overrides: dict):
    """``loads_<body>.png`` for each body held in the sweep's waves: Fx, Fy and M_B per unit wave
    amplitude against potential flow's exciting loads (open water, and the tank where that form
    applies)."""

    names = sorted({k.split(".")[0] for row in rows for k in row if k.endswith("_per_wave")})
    if not names:
        return
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415


    scene = load_scene(scene_path, overrides)
    for name in names:
        spec = next(b for b in scene.bodies if b.name == name)
        values = sorted({r["value"] for r in rows if any(k.startswith(f"{name}.") and k.endswith("_per_wave") for k in r)})
        curves = list(_theory_curves(spec, scene, key, values,
                                     lambda box, T, h: np.abs(box.coefficients(2 * math.pi / T).exciting)))
        fig, axes = plt.subplots(3, 1, figsize=(6.5, 8), sharex=True)
        for ax, (column, mode) in zip(axes, LOADS):
            pts = [(r["value"], r[f"{name}.{column}_per_wave"]) for r in rows if f"{name}.{column}_per_wave" in r]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="MPS")
            top = max([p[1] for p in pts] + [0.0])
            for tank, style, label, grid, loads in curves:
                ax.plot(grid, [v[MODES.index(mode)] for v in loads], style, lw=0.9, label=label)
                if not tank:
                    top = max([top] + [v[MODES.index(mode)] for v in loads])
            if curves and ax.get_ylim()[1] > 2.0 * top > 0:
                ax.set_ylim(0, 2.0 * top)        # a cavity resonance of the tank theory would flatten the rest
            ax.set_ylabel(f"{column} / a ({'N m' if column == 'M_B' else 'N'} / m per m)")
            ax.grid(alpha=0.3)
            ax.legend(fontsize=8)
        axes[-1].set_xlabel("wave period T (s)" if key == "wavemaker.period" else key)
        fig.suptitle(f"{name}: wave loads, held")
        fig.tight_layout()
        fig.savefig(out / f"loads_{name}.png", dpi=110)
        plt.close(fig)


def _plot_solitary_runup(out: Path, key: str, rows: list[dict]):
    """``runup_<gauge>.png`` for a sweep of a solitary wave's ``wavemaker.height``: the highest edge on the
    beach against Synolakis's law, over H."""
    names = sorted({k[:-len(".runup_synolakis")] for row in rows for k in row if k.endswith(".runup_synolakis")})
    if key != "wavemaker.height" or not names:
        return
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    for name in names:
        pts = [(r["value"], r[f"{name}.highest"], r[f"{name}.runup_synolakis"]) for r in rows
               if r.get(f"{name}.highest") is not None]
        if not pts:
            continue
        H, measured, law = (np.array(v, float) for v in zip(*sorted(pts)))
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        ax.plot(H * 1000, measured * 1000, "o-", label="MPS: highest edge on the beach")
        ax.plot(H * 1000, law * 1000, "k--", label="Synolakis (1987): 2.831 h sqrt(cot b) (H/h)^1.25")
        ax.set_xlabel("solitary wave height H (mm)")
        ax.set_ylabel("runup R (mm)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out / f"runup_{name}.png", dpi=110)
        plt.close(fig)


def _theory_curves(spec, scene, key: str, periods: list[float], response):
    """(tank, style, label, periods, values) of linear potential flow for a period sweep's plot, in open
    water and in the tank where that form applies: ``response(box, T, hydrostatics)`` at 60 periods (120
    in the tank, whose resonances are sharp) from 0.8 x the shortest swept to 1.2 x the longest."""

    if key != "wavemaker.period" or not periods:
        return
    for tank, style, label in ((False, "k--", "linear potential flow, open water"),
                               (True, "k-", "linear potential flow in this tank (reflecting paddle)")):
        box = body_theory(spec, scene, modes=20, tank=tank)  # 20 modes: within ~1 % of converged, 4x cheaper
        if box is None:
            continue
        h = hydrostatics(spec, scene)
        grid = np.linspace(0.8 * min(periods), 1.2 * max(periods), 120 if tank else 60)
        yield tank, style, label, grid, [response(box, T, h) for T in grid]


def _plot_translation_rao(out: Path, key: str, rows: list[dict], scene_path: str, overrides: dict):
    """``rao_<body>_<dof>.png`` for each free surge or heave in the sweep: the MPS amplitude over the
    wave amplitude against linear potential flow (open water, and the tank where that form applies)."""
    series = sorted({tuple(k[:-len("_rao")].split(".", 1)) for row in rows for k in row
                     if k.endswith(("surge_rao", "heave_rao"))})
    if not series:
        return
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    scene = load_scene(scene_path, overrides)
    for name, dof in series:
        pts = [(r["value"], r[f"{name}.{dof}_rao"]) for r in rows if f"{name}.{dof}_rao" in r]
        fig, ax = plt.subplots(figsize=(6.5, 4))
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="MPS")
        spec = next(b for b in scene.bodies if b.name == name)

        def rao_of(box, T, h, dof=dof, spec=spec):

            return abs(potential_flow_response(box, 2 * math.pi / T, spec.free, spec.body_mass, spec.body_inertia,
                                               h["C44"], 1.0, mooring=spec_mooring_matrices(spec, scene)).get(dof, 0.0))

        for tank, style, label, grid, rao in _theory_curves(spec, scene, key, [p[0] for p in pts], rao_of):
            ax.plot(grid, rao, style, lw=0.9, label=label)
        ax.set_xlabel("wave period T (s)" if key == "wavemaker.period" else key)
        ax.set_ylabel(f"{dof} RAO  (amplitude / a)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.suptitle(f"{name}: {dof} response amplitude operator")
        fig.tight_layout()
        fig.savefig(out / f"rao_{name}_{dof}.png", dpi=110)
        plt.close(fig)


def _plot_rao(out: Path, key: str, rows: list[dict], scene_path: str, overrides: dict):
    bodies = sorted({k.split(".")[0] for row in rows for k in row if k.endswith(".rao")})
    if not bodies:
        return
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415


    scene = load_scene(scene_path, overrides)
    for name in bodies:
        fig, ax = plt.subplots(figsize=(6.5, 4))
        pts = [(r["value"], r[f"{name}.rao"]) for r in rows if f"{name}.rao" in r]
        if key == "wavemaker.period":
            ax.set_xlabel("wave period T (s)")
        else:
            ax.set_xlabel(key)
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", label="MPS")
        top = math.inf
        spec = next(b for b in scene.bodies if b.name == name)
        steady = [(r["value"], r[f"{name}.steady_amplitude_deg"] / r[f"{name}.amplitude_deg"] * r[f"{name}.rao"])
                  for r in rows if r.get(f"{name}.amplitude_deg") and f"{name}.steady_amplitude_deg" in r]
        if steady:
            ax.plot([p[0] for p in steady], [p[1] for p in steady], "s:", ms=4, label="MPS, free roll fitted beside")
        def rao_of(box, T, h, spec=spec):
            k = wavenumber(T, scene.water.depth, scene.physics.gravity)
            return potential_flow_roll_amplitude(box, 2 * math.pi / T, spec.body_inertia, h["C44"], 1.0,
                                                 free=spec.free, mass=spec.body_mass) / k

        for tank, style, label, grid, rao in _theory_curves(spec, scene, key, [p[0] for p in pts], rao_of):
            ax.plot(grid, rao, style, lw=0.9, label=label)
            if not tank:
                top = 2.0 * max([max(rao)] + [p[1] for p in pts + steady])
        if key == "wavemaker.period" and pts and ax.get_ylim()[1] > top:
            ax.set_ylim(0, top)          # a cavity resonance of the tank theory would flatten the rest
        ax.set_ylabel("roll RAO  theta / (k a)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.suptitle(f"{name}: roll response amplitude operator")
        fig.tight_layout()
        fig.savefig(out / f"rao_{name}.png", dpi=110)
        plt.close(fig)
