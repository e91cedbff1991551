"""A moving tank (``tank.motion``): its prescribed sway or roll, the frame the fluid is solved in, the
fluid's load on the tank, and linear sloshing theory to compare with.

The fluid is solved in the tank's coordinates, where walls, dummies and gauges stay put.  There the
particles feel, besides the pressure and viscous forces, the frame's forces per unit mass (a tank
origin ``O`` accelerating at ``a_O`` and turning at ``omega = theta'``, ``alpha = theta''``, about
``O``; ``r`` a particle's position from ``O``, ``v`` its velocity in the tank):

    f = R(-theta) g - R(-theta) a_O + alpha (r_y, -r_x) + omega^2 r + 2 omega (v_y, -v_x)

(gravity turned into the tank's axes, the translation's inertia, the Euler, centrifugal and Coriolis
forces).  A sway has ``theta = 0`` and ``a_O = (x'', 0)``; a roll has ``a_O = 0`` and ``O`` on the axis.
The solver takes the first four terms as the body force of the explicit stage and of the dummies'
hydrostatic extrapolation, and adds Coriolis in the explicit stage.  All quantities are those of the
step's start time.

The fluid's load on the tank comes from its momentum: over an output interval, the mean force the
tank exerts on the fluid is the change of the fluid's momentum (in the earth's axes) over the interval
less its weight, and the mean moment about ``O`` the change of its angular momentum less the weight's
moment (by the trapezoid rule; for a sway, less the moment of the reference point's motion).  The
fluid's load on the tank is minus that.  It is exact in the discrete sense (every impulse the fluid
got from the walls, the collisions and the frame is counted) and needs no wall pressures.
"""
from __future__ import annotations

import math
from typing import Optional

import numpy as np

from .scene import FLUID


def reference_point(scene) -> tuple[float, float]:
    """The point a moving tank turns about and its loads' moments are taken about, in the tank's
    coordinates: a roll's ``axis`` (default the floor's centre), a sway's floor centre."""
    m = scene.tank.motion
    if m.type == "roll" and m.axis is not None:
        return tuple(m.axis)
    return 0.5 * scene.tank.length, 0.0


class TankMotionHistory:
    """``tank.motion`` as functions of time: ``f(t) = r(t) A sin(omega t)`` with the half-cosine ramp
    ``r = (1 - cos(pi t / t_ramp)) / 2`` over ``ramp_periods`` periods (the wave-maker's), and its two
    derivatives in closed form.  ``A`` is metres for a sway and radians for a roll.  With ``cycles`` the
    motion stops at ``t_stop = cycles T``: ``r`` is then the ramp up times the same ramp run backwards from
    ``t_stop``, and zero after it."""

    def __init__(self, scene):
        m = scene.tank.motion
        self.kind = m.type
        self.period = m.period
        self.omega = 2.0 * math.pi / m.period
        self.amplitude = m.amplitude if m.type == "sway" else math.radians(m.amplitude)
        self.ramp_time = m.ramp_periods * m.period
        self.gravity = scene.physics.gravity
        #: when the motion stops (inf: never)
        self.stop_time = m.cycles * m.period if m.cycles is not None else math.inf
        self.origin = reference_point(scene)

    def _ramp_up(self, t: float) -> tuple[float, float, float]:
        if self.ramp_time <= 0 or t >= self.ramp_time:
            return 1.0, 0.0, 0.0
        if t <= 0:
            return 0.0, 0.0, 0.0
        a = math.pi / self.ramp_time
        return 0.5 * (1 - math.cos(a * t)), 0.5 * a * math.sin(a * t), 0.5 * a * a * math.cos(a * t)

    def _ramp(self, t: float) -> tuple[float, float, float]:
        if t >= self.stop_time:
            return 0.0, 0.0, 0.0
        u, du, ddu = self._ramp_up(t)
        if not math.isfinite(self.stop_time):
            return u, du, ddu
        d, dd, ddd = self._ramp_up(self.stop_time - t)         # the ramp backwards: d' = -u'(t_stop - t)
        dd = -dd
        return u * d, du * d + u * dd, ddu * d + 2 * du * dd + u * ddd

    def motion(self, t: float) -> tuple[float, float, float]:
        """(f, f', f''): the sway's x or the roll's theta (m or rad) and its two time derivatives."""
        r, dr, ddr = self._ramp(t)
        w, A = self.omega, self.amplitude
        s, c = math.sin(w * t), math.cos(w * t)
        return r * A * s, A * (dr * s + r * w * c), A * (ddr * s + 2 * dr * w * c - r * w * w * s)

    def pose(self, t: float) -> tuple[float, float]:
        """(x in m, theta in rad) of the tank at ``t``."""
        f = self.motion(t)[0]
        return (f, 0.0) if self.kind == "sway" else (0.0, f)

    def frame(self, t: float) -> tuple[float, float, float, float]:
        """(g_x, g_y, omega, alpha): gravity less the translation's acceleration, in the tank's axes,
        and the tank's angular velocity and acceleration (the solver's frame terms, module docstring)."""
        f, df, ddf = self.motion(t)
        if self.kind == "sway":
            return -ddf, -self.gravity, 0.0, 0.0
        return -self.gravity * math.sin(f), -self.gravity * math.cos(f), df, ddf


class TankLoad:
    """The fluid's load on the moving tank, as means over each output interval (module docstring):
    ``Fx, Fy`` in the earth's axes (N/m, the fluid's weight included) and ``M`` about the reference point
    (the roll axis, or the floor's centre for a sway; N m/m, positive anticlockwise)."""

    def __init__(self, scene, particles, history: TankMotionHistory, particle_area: float):
        self.history = history
        self.fluid = particles.kind == FLUID
        self.mass = scene.physics.density * particle_area
        self.origin = np.asarray(history.origin)
        self._last = None

    def _moments(self, state: dict, t: float):
        """(P (2,), H, the weight's moment, the relative momentum (2,), the origin's velocity (2,)) in the
        earth's axes about the reference point, at ``t``."""
        h = self.history
        f, df, _ = h.motion(t)
        x = state["position"][self.fluid] - self.origin
        v = state["velocity"][self.fluid]
        m = self.mass
        if h.kind == "sway":
            v_origin = np.array([df, 0.0])
            v_in = v + v_origin
            weight = -m * h.gravity * x[:, 0].sum()                     # r x (0, -m g)
            H = m * np.sum(x[:, 0] * v_in[:, 1] - x[:, 1] * v_in[:, 0])
            P = m * v_in.sum(axis=0)
            return P, H, weight, m * v.sum(axis=0), v_origin
        c, s = math.cos(f), math.sin(f)
        v_in_tank = v + df * np.stack([-x[:, 1], x[:, 0]], axis=1)      # v + omega z x r, tank axes
        H = m * np.sum(x[:, 0] * v_in_tank[:, 1] - x[:, 1] * v_in_tank[:, 0])   # a rotation keeps r x v
        Pt = m * v_in_tank.sum(axis=0)
        P = np.array([c * Pt[0] - s * Pt[1], s * Pt[0] + c * Pt[1]])
        gx, gy = -h.gravity * s, -h.gravity * c                          # gravity in the tank's axes
        weight = m * np.sum(x[:, 0] * gy - x[:, 1] * gx)
        return P, H, weight, np.zeros(2), np.zeros(2)

    def saved(self) -> np.ndarray:
        """The previous row's moments, flat (for checkpoints; empty before the first row)."""
        if self._last is None:
            return np.zeros(0)
        t, P, H, W, Q, V = self._last
        return np.array([t, *P, H, W, *Q, *V])

    def load(self, flat: np.ndarray):
        if len(flat) == 9:
            self._last = (flat[0], flat[1:3].copy(), flat[3], flat[4], flat[5:7].copy(), flat[7:9].copy())

    def reset(self, state: dict, t: float):
        self._last = (t, *self._moments(state, t))

    def row(self, state: dict, t: float) -> dict:
        """``tank.csv``'s row at ``t``: the pose and the loads' means since the previous row (NaN at the
        first)."""
        x, theta = self.history.pose(t)
        row = {"t": t, "x": x, "theta_deg": math.degrees(theta), "Fx": math.nan, "Fy": math.nan, "M": math.nan}
        now = (t, *self._moments(state, t))
        if self._last is not None and now[0] > self._last[0]:
            t0, P0, H0, W0, Q0, V0 = self._last
            t1, P1, H1, W1, Q1, V1 = now
            span = t1 - t0
            weight_force = np.array([0.0, -self.mass * self.fluid.sum() * self.history.gravity])
            force_on_fluid = (P1 - P0) / span - weight_force
            # dH_O/dt = M_O + external weight moment - v_O x P_rel for a moving reference point O
            drift = 0.5 * (_cross(V0, Q0) + _cross(V1, Q1))
            moment_on_fluid = (H1 - H0) / span - 0.5 * (W0 + W1) + drift
            row.update(Fx=-force_on_fluid[0], Fy=-force_on_fluid[1], M=-moment_on_fluid)
        self._last = now
        return row


def _cross(a, b) -> float:
    return float(a[0] * b[1] - a[1] * b[0])


TANK_COLUMNS = ["t", "x", "theta_deg", "Fx", "Fy", "M"]


# ---------------------------------------------------------------------------------------------- theory
def natural_frequencies(length: float, depth: float, modes: int = 5, gravity: float = 9.81) -> np.ndarray:
    """Linear sloshing's natural angular frequencies of a rectangular tank, ``omega_n^2 = g k_n
    tanh(k_n h)`` with ``k_n = n pi / L``, for n = 1 .. ``modes`` (Faltinsen and Timokha 2009, eq. 4.9)."""
    k = np.arange(1, modes + 1) * math.pi / length
    return np.sqrt(gravity * k * np.tanh(k * depth))


def sway_response(length: float, depth: float, amplitude: float, period: float, gravity: float = 9.81,
                  density: float = 1000.0, modes: int = 2000, at: Optional[float] = None) -> dict:
    """Steady linear response of a rectangular tank swayed as ``x = A sin(omega t)``: the elevation at
    the right wall ``eta = E sin(omega t)`` and the fluid's horizontal force on the tank ``F = Q sin(omega
    t)``, from the modal solution (the odd modes, which the sway excites; Faltinsen and Timokha 2009,
    ch. 5):

        E = (4 A omega^2 L / (g pi^2)) sum_odd omega_n^2 / (n^2 (omega_n^2 - omega^2))
        Q = A omega^2 [rho L h + rho omega^2 L / (2 g) sum_odd a_n^2 omega_n^2 / (omega_n^2 - omega^2)],
            a_n = -4 L / (n pi)^2

    (the tank's acceleration ``x''`` felt as a body force, the free surface's ``phi_t + g eta + x'' x = 0``;
    the force from the fluid's momentum ``rho L h x' + rho d/dt int x eta dx``).  E and Q are signed:
    both positive below the first resonance.  With ``at`` (metres from the left wall) E is the elevation
    there, ``(A omega^2 / g) [s - L/2 + sum_odd a_n omega^2 cos(k_n s) / (omega_n^2 - omega^2)]``.  Returns E,
    Q, and the first natural period."""
    w = 2.0 * math.pi / period
    n = np.arange(1, 2 * modes, 2, dtype=float)
    wn = np.sqrt(gravity * n * math.pi / length * np.tanh(n * math.pi / length * depth))
    # omega_n^2 / (omega_n^2 - omega^2) = 1 + omega^2 / (omega_n^2 - omega^2): the sums of the 1s in closed
    # form (sum_odd 1/n^2 = pi^2/8, sum_odd a_n^2 = L^2/6), the rest converging as n^-3 and n^-5
    dynamic = w ** 2 / (wn ** 2 - w ** 2)
    E = 4.0 * amplitude * w ** 2 * length / (gravity * math.pi ** 2) * (math.pi ** 2 / 8 + np.sum(dynamic / n ** 2))
    a_n = -4.0 * length / (n * math.pi) ** 2
    if at is not None:
        E = amplitude * w ** 2 / gravity * (at - 0.5 * length + np.sum(a_n * dynamic * np.cos(n * math.pi * at / length)))
    Q = amplitude * w ** 2 * density * (length * depth + w ** 2 * length / (2 * gravity)
                                        * (length ** 2 / 6 + np.sum(a_n ** 2 * dynamic)))
    return {"wall_elevation": float(E), "force": float(Q), "first_period": float(2 * math.pi / wn[0])}


def quasi_static_roll_moment(length: float, depth: float, axis_height: float, theta: float,
                             gravity: float = 9.81, density: float = 1000.0) -> float:
    """The moment of the fluid on a rectangular tank turned slowly to ``theta`` (rad, small) about an
    axis ``axis_height`` above its floor, its surface level: ``rho g theta (L h (h/2 - a) + L^3/12)``
    (the weight's arm from the tank's centroid above the axis, and the free surface's ``i/V = L^2/(12 h)``
    shift of the centroid to the low side).  Anticlockwise positive: it heels the tank further."""
    return density * gravity * theta * (length * depth * (0.5 * depth - axis_height) + length ** 3 / 12.0)


def roll_response(length: float, depth: float, axis_height: float, amplitude: float, period: float,
                  gravity: float = 9.81, density: float = 1000.0, modes: int = 2000,
                  at: Optional[float] = None, axis_x: Optional[float] = None) -> dict:
    """Steady linear response of a rectangular tank rolled as ``theta = A sin(omega t)`` (rad) about an
    axis ``axis_height`` above the floor and ``axis_x`` from the left wall (default the centreline): the
    fluid's moment on the tank about the axis ``M = Q sin(omega t)`` (its first harmonic; an axis off the
    centreline adds the weight's constant moment ``-rho g L h (L/2 - x_O)``) and the elevation in the tank's
    axes ``E sin(omega t)`` at ``at`` metres from the left wall (default the right wall).

    The earth-frame potential ``phi = theta' Psi + sum_n c_n(t) cos(k_n s) cosh(k_n z) / cosh(k_n h)``
    (``s`` from the left wall, ``z`` from the floor; odd n), where ``Psi`` (a Stokes-Joukowski potential)
    meets the walls' normal velocity ``(z x r).n`` and is zero on the still surface: ``Psi = -(s - L/2)(z -
    z_O) + G``, ``G`` the cosine series that corrects the floor's condition.  The free surface gives
    ``c_n'' + omega_n^2 c_n = -g d_n theta'`` with ``d_n`` the coefficients of ``Psi_z`` on the surface, and
    Green's identity on the walls' pressure gives

        Q = A [rho g (L h (h/2 - z_O) + L^3/12) + rho omega^2 J + rho g omega^2 (L/2) sum d_n^2 / (omega_n^2 - omega^2)]
        E = -A [omega^2 sum d_n cos(k_n s) / (omega_n^2 - omega^2) + s - L/2]

    with ``J = int |grad Psi|^2`` over the water (the frozen surface's inertia).  Its static limit is
    :func:`quasi_static_roll_moment`.  An axis ``delta = L/2 - x_O`` off the centreline moves the water up
    and down with the tank as well: ``Psi`` gains ``delta (z - h)`` (a uniform vertical flow, zero on the
    surface), which adds ``delta^2 L h`` to J (the water's mass times delta^2) and a uniform rise of the
    surface with the tank, so E is unchanged and the static moment too (the uniform pressure of that rise
    takes back the floor's ``rho g theta L delta^2``).  Returns Q, E, J, the static moment and the first
    natural period."""
    w = 2.0 * math.pi / period
    h, zO, L = depth, axis_height, length
    n = np.arange(1, 2 * modes, 2, dtype=float)
    k = n * math.pi / L
    wn2 = gravity * k * np.tanh(k * h)
    b = -4.0 * L / (n * math.pi) ** 2                      # s - L/2 = sum_odd b_n cos(k_n s)
    B = 2.0 * b / k
    with np.errstate(over="ignore"):
        sech = 1.0 / np.cosh(np.minimum(k * h, 700.0))
    d = b * (-1.0 + k * (h - zO) * np.tanh(k * h) + 2.0 * sech)
    # J = the walls' integral of Psi Psi_n (Psi = 0 on the surface): both side walls alike, and the floor
    xg, wg = np.polynomial.legendre.leggauss(400)
    z = 0.5 * h * (xg + 1.0)
    wz = 0.5 * h * wg
    kz = np.outer(z, k)
    ratio_c = np.exp(-k * h + kz) * (1 + np.exp(-2 * kz)) / (1 + np.exp(-2 * k * h))      # cosh(kz)/cosh(kh)
    ratio_s = np.exp(-kz) * (1 - np.exp(-2 * (k * h - kz))) / (1 + np.exp(-2 * k * h))     # sinh(k(h-z))/cosh(kh)
    psi_left = 0.5 * L * (z - zO) + (ratio_c * (b * (h - zO)) - ratio_s * B).sum(axis=1)
    side = np.sum(wz * psi_left * (z - zO))
    sg = 0.5 * L * (xg + 1.0)
    ws = 0.5 * L * wg
    floor_c = 2.0 * np.exp(-k * h) / (1 + np.exp(-2 * k * h))                           # 1/cosh(kh)
    floor_s = np.tanh(k * h)                                                               # sinh(kh)/cosh(kh)
    psi_floor = -(sg - 0.5 * L) * (0.0 - zO) + (np.cos(np.outer(sg, k)) * (b * (h - zO) * floor_c - B * floor_s)).sum(axis=1)
    floor = np.sum(ws * psi_floor * -(sg - 0.5 * L))
    delta = 0.0 if axis_x is None else 0.5 * L - axis_x
    J = 2.0 * side + floor + delta ** 2 * L * h
    static = density * gravity * (L * h * (0.5 * h - zO) + L ** 3 / 12.0)
    Q = amplitude * (static + density * w ** 2 * J + density * gravity * w ** 2 * 0.5 * L * np.sum(d ** 2 / (wn2 - w ** 2)))
    s_at = L if at is None else at
    E = -amplitude * (w ** 2 * np.sum(d * np.cos(k * s_at) / (wn2 - w ** 2)) + s_at - 0.5 * L)
    return {"moment": float(Q), "wall_elevation": float(E), "inertia": float(density * J),
            "static_moment": float(amplitude * static), "first_period": float(2 * math.pi / math.sqrt(wn2[0]))}


def fit_harmonic(t: np.ndarray, y: np.ndarray, period: float, extra_periods: Optional[list] = None) -> tuple:
    """Least-squares ``y = a sin(w t) + b cos(w t) + c`` (plus a sine and cosine at each of
    ``extra_periods``, roll_analysis.harmonic_coefficients); returns (amplitude, phase in rad of
    ``sin(w t + phase)``) of the first frequency."""
    from .roll_analysis import harmonic_coefficients

    a, b, _ = harmonic_coefficients(t, y, 2.0 * math.pi / period, [2.0 * math.pi / T for T in extra_periods or []])
    return math.hypot(a, b), math.atan2(b, a)


def linear_response(scene, at: Optional[float] = None) -> Optional[dict]:
    """Linear theory for a scene's moving tank (``sway_response`` or ``roll_response``, the elevation at
    ``at``), or None where it does not apply (water given as blocks)."""
    m = scene.tank.motion
    if m is None or scene.water.depth is None:
        return None
    L, h, g, rho = scene.tank.length, scene.water.depth, scene.physics.gravity, scene.physics.density
    if m.type == "sway":
        return sway_response(L, h, m.amplitude, m.period, g, rho, at=at)
    axis = reference_point(scene)
    return roll_response(L, h, axis[1], math.radians(m.amplitude), m.period, g, rho, at=at, axis_x=axis[0])


def analyze_tank(run_dir, scene, start: Optional[float] = None, end: Optional[float] = None) -> dict:
    """The steady response of a moving tank's run against linear theory: the first harmonic at the
    forcing period (the first free mode fitted beside it, which the ramp starts) of every elevation
    gauge and of the load that theory gives (``Fx`` for a sway, ``M`` for a roll), over [start, end]
    (default: from two periods after the ramp to the end)."""
    import csv
    from pathlib import Path

    m = scene.tank.motion
    run_dir = Path(run_dir)
    history = TankMotionHistory(scene)
    if math.isfinite(history.stop_time):          # the forced response ends where the ramp down starts
        end = min(end if end is not None else math.inf, history.stop_time - history.ramp_time)
    modes = natural_frequencies(scene.tank.length, scene.water.depth or 0.0, 3, scene.physics.gravity) \
        if scene.water.depth else None
    free = [2 * math.pi / modes[0]] if modes is not None else []
    wall = linear_response(scene)
    t0 = start if start is not None else (m.ramp_periods + 2) * m.period
    out = {"motion": m.type, "period": m.period, "window": [t0, end if end is not None and math.isfinite(end) else None],
           "natural_periods": [float(2 * math.pi / w) for w in modes] if modes is not None else None,
           "gauges": {}, "load": None}

    def fit(t, y):
        keep = (t >= t0) & (t <= (end if end is not None else math.inf)) & np.isfinite(y)
        if keep.sum() < 8 or t[keep][-1] - t[keep][0] < m.period:
            return None
        periods = [T for T in free if abs(T - m.period) > 0.05 * m.period]
        amplitude, phase = fit_harmonic(t[keep], y[keep], m.period, periods)
        return {"amplitude": amplitude, "phase_rad": phase}

    with open(run_dir / "gauges.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    t = np.array([float(r["t"]) for r in rows])
    for g in (g for g in scene.gauges if g.type == "elevation"):
        r = fit(t, np.array([float(row[g.name]) for row in rows]))
        if r is None:
            continue
        theory = linear_response(scene, at=g.x)
        if theory is not None:
            r["theory"] = abs(theory["wall_elevation"])
            if _off_the_nodes(scene, g.x, wall):
                r["error"] = r["amplitude"] / r["theory"] - 1
            else:
                r["note"] = "near a node of the forced modes: no relative error"
        out["gauges"][g.name] = r
    if math.isfinite(history.stop_time) and modes is not None:
        out["free"] = _free_sloshing(scene, history, t, rows, free[0], wall)
    with open(run_dir / "tank.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if len(rows) > 2:
        t = np.array([float(r["t"]) for r in rows])
        mid = t - 0.5 * (t[1] - t[0])                  # the loads are means over the interval before
        key = "Fx" if m.type == "sway" else "M"
        r = fit(mid, np.array([float(row[key]) for row in rows]))
        if r is not None:
            r["column"] = key
            if wall is not None:
                value = wall["force"] if m.type == "sway" else wall["moment"]
                r["theory"] = abs(value)
                r["error"] = r["amplitude"] / r["theory"] - 1
            out["load"] = r
    return out


def _off_the_nodes(scene, x: float, wall: Optional[dict]) -> bool:
    """Whether linear theory's forced elevation at ``x`` is at least 5 % of the wall's (``wall``:
    :func:`linear_response` of the scene; no theory: yes)."""
    if wall is None:
        return True
    return abs(linear_response(scene, at=x)["wall_elevation"]) >= 0.05 * abs(wall["wall_elevation"])


def _free_sloshing(scene, history: TankMotionHistory, t, rows, first_period: float, wall: Optional[dict]) -> dict:
    """After a motion with ``cycles`` stops: each wall gauge's free sloshing (the elevation gauges that
    are no node of the forced modes), its damped period from turning points two apart against the first
    natural period, and its damping ratio from the swings' logarithmic decrement (roll_analysis'
    translation_decay_analysis).  Turning points closer than 30 % of the largest swing (the higher modes'
    ripples) are passed over."""
    from .roll_analysis import translation_decay_analysis

    out = {"from": history.stop_time, "theory_period": first_period, "gauges": {}}
    after = t >= history.stop_time
    if t[after].size < 4 or t[-1] - history.stop_time < 2 * first_period:
        out["note"] = (f"the record ends {t[-1] - history.stop_time:.3g} s after the motion stops: too short for "
                       f"two free periods ({first_period:.3g} s each)")
        return out
    for g in scene.gauges:
        if g.type != "elevation" or not _off_the_nodes(scene, g.x, wall):
            continue
        eta = np.array([float(r[g.name]) for r in rows])[after]
        swing = float(np.nanmax(eta) - np.nanmin(eta))
        r = translation_decay_analysis(t[after], eta, 0.3 * swing)
        entry = {"period": r["period"], "periods": r["periods"],
                 "damping_ratio": float(np.mean(r["damping_ratios"])) if r["damping_ratios"] else math.nan}
        if math.isfinite(r["period"]):
            entry["period_error"] = r["period"] / first_period - 1
        out["gauges"][g.name] = entry
    return out
