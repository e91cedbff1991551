"""Plots of a run's time series, written beside the data (matplotlib, Agg backend: no display)."""
from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

UNITS = {"elevation": "m", "front": "m", "column_height": "m", "pressure": "Pa", "runup": "m"}


def _read(path: Path) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: np.array([float(r[k]) if r[k] not in ("", "nan") else np.nan for r in rows]) for k in rows[0]}


def _save(plt, fig, title: str, path: Path) -> Path:
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_run(run_dir: Path, scene) -> list[Path]:
    import matplotlib  # noqa: PLC0415

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    run_dir = Path(run_dir)
    written = []
    g = _read(run_dir / "gauges.csv") if (run_dir / "gauges.csv").exists() else {}
    if g and len(g) > 1:
        gauges = scene.gauges
        fig, axes = plt.subplots(len(gauges), 1, figsize=(8, 2.2 * len(gauges) + 0.6), sharex=True, squeeze=False)
        for ax, gauge in zip(axes[:, 0], gauges):
            ax.plot(g["t"], g[gauge.name], lw=1.2, label=gauge.name)
            ax.set_ylabel(f"{gauge.type} ({UNITS[gauge.type]})")
            ax.legend(loc="best", fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1, 0].set_xlabel("t (s)")
        written.append(_save(plt, fig, f"{scene.name}: gauges", run_dir / "gauges.png"))
    d = _read(run_dir / "diagnostics.csv") if (run_dir / "diagnostics.csv").exists() else {}
    if d:
        fig, axes = plt.subplots(2, 2, figsize=(10, 6), sharex=True)
        axes[0, 0].plot(d["t"], d["cg_iterations"], lw=1)
        axes[0, 0].set_ylabel("CG iterations")
        solved = d["cg_residual"] > 0            # t = 0 has no solve (a residual of 0): left out of the log axis
        axes[0, 1].semilogy(d["t"][solved], d["cg_residual"][solved], lw=1)
        axes[0, 1].axhline(scene.solver.tolerance, color="k", ls="--", lw=0.8, label="tolerance")
        axes[0, 1].set_ylabel("CG residual / ||b||")
        axes[0, 1].legend(fontsize=8)
        axes[1, 0].plot(d["t"], d["courant"], lw=1)
        axes[1, 0].axhline(0.2, color="k", ls="--", lw=0.8, label="warning level")
        axes[1, 0].set_ylabel("Courant number")
        if scene.time.adaptive and "dt" in d:
            axes[1, 0].axhline(scene.time.courant, color="C2", ls=":", lw=0.8, label="adaptive target")
            twin = axes[1, 0].twinx()
            twin.plot(d["t"], d["dt"] * 1e3, color="C1", lw=1)
            twin.set_ylabel("adaptive dt (ms)", color="C1")
        axes[1, 0].legend(fontsize=8)
        v0 = d["fluid_volume"][0]
        axes[1, 1].plot(d["t"], (d["fluid_volume"] / v0 - 1) * 100, lw=1)
        axes[1, 1].set_ylabel("fluid volume change (%)")
        for ax in axes.ravel():
            ax.grid(alpha=0.3)
        for ax in axes[1]:
            ax.set_xlabel("t (s)")
        written.append(_save(plt, fig, f"{scene.name}: solver diagnostics", run_dir / "diagnostics.png"))
    k = _read(run_dir / "tank.csv") if (run_dir / "tank.csv").exists() else {}
    if k and len(k["t"]) > 1:
        roll = scene.tank.motion is not None and scene.tank.motion.type == "roll"
        fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
        axes[0].plot(k["t"], k["theta_deg"] if roll else k["x"] * 1000, lw=1.2)
        axes[0].set_ylabel("roll (deg)" if roll else "sway (mm)")
        axes[1].plot(k["t"], k["Fx"], lw=1, label="Fx")
        axes[1].plot(k["t"], k["Fy"] - np.nanmedian(k["Fy"]), lw=1, label="Fy - its median")
        axes[1].set_ylabel("fluid's force on the tank (N/m)")
        axes[1].legend(fontsize=8)
        axes[2].plot(k["t"], k["M"], lw=1)
        axes[2].set_ylabel("moment (N m/m)")
        axes[2].set_xlabel("t (s)")
        for ax in axes:
            ax.grid(alpha=0.3)
        written.append(_save(plt, fig, f"{scene.name}: the tank's motion and the fluid's load on it (interval means)", run_dir / "tank.png"))
    return written
