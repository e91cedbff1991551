"""Linear wave-maker theory (docs/method/wave-maker.md; docs/validation/references.md).

* dispersion relation ``omega^2 = g k tanh(k h)``, solved for ``k`` at any depth and period;
* Biesel transfer function of a piston, ``H/S = 2 (cosh 2kh - 1) / (sinh 2kh + 2kh)``, and of a flap
  hinged ``l`` above the bottom, ``H/S = 4 sinh(kh) [k(h - l) sinh kh - cosh kh + cosh kl] /
  [k (h - l) (sinh 2kh + 2kh)]`` with ``S`` the stroke at the still water level (both from the general
  ``H/S = 4 k sinh(kh) int_0^h s(z) cosh(kz) dz / (sinh 2kh + 2kh)`` for a stroke profile ``S s(z)``;
  Dean & Dalrymple 1991, section 6.2);
* paddle motion ``X(t) = r(t) S/2 sin(omega t)`` at the still water level with a smooth ramp ``r`` over
  ``ramp_periods`` periods (``r = (1 - cos(pi t / t_ramp)) / 2``, so displacement, velocity and
  acceleration start from zero); a flap turns about its hinge by ``atan(X / (h - l))``.
* **irregular waves** (``wavemaker.wave: irregular``, piston or flap): a JONSWAP spectrum of significant
  height ``H_m0`` and peak period ``T_p`` as ``components`` linear waves on a uniform frequency grid over
  ``band`` (multiples of the peak frequency), with deterministic amplitudes and seeded random phases
  (the random-phase method), each made by the paddle through its own transfer function
  (:class:`IrregularMotion`);
* a **solitary wave** (``wavemaker.wave: solitary``, a piston): Boussinesq's wave ``eta = H sech^2(kappa
  (c (t - t_c) - x))``, ``kappa = sqrt(3 H / (4 h^3))``, ``c = sqrt(g (h + H))``, made by Goring's (1978)
  piston, which moves with the wave's depth-averaged velocity at its own face, ``dX/dt = c eta(X, t) /
  (h + eta(X, t))`` (:class:`SolitaryMotion`).
"""
from __future__ import annotations

import functools
import math

import numpy as np

from taichi_mps.geometry.outline import body_x_span


def wavenumber(period: float, depth: float, gravity: float = 9.81) -> float:
    """k from the dispersion relation, by Newton's method from Eckart's approximation (converges in
    a few iterations from shallow to deep water)."""
    if period <= 0 or depth <= 0 or gravity <= 0:
        raise ValueError("period, depth and gravity must be positive")
    omega = 2.0 * math.pi / period
    k0 = omega * omega / gravity                       # deep-water wavenumber
    k = k0 / math.sqrt(math.tanh(k0 * depth))          # Eckart (1952): within 5 % everywhere
    for _ in range(50):
        t = math.tanh(k * depth)
        f = gravity * k * t - omega * omega
        df = gravity * t + gravity * k * depth * (1.0 - t * t)
        step = f / df
        k -= step
        if abs(step) < 1e-15 * k:
            break
    return k


def biesel_ratio(kh: float) -> float:
    """Wave height over piston stroke, H/S (Biesel & Suquet 1951)."""
    if kh > 350:                                     # cosh/sinh overflow; the ratio tends to 2
        return 2.0
    return 2.0 * (math.cosh(2 * kh) - 1.0) / (math.sinh(2 * kh) + 2 * kh)


def flap_ratio(k: float, depth: float, hinge_height: float = 0.0) -> float:
    """Wave height over the stroke at the still water level, H/S, of a flap hinged ``hinge_height`` above
    the bottom (0: a bottom-hinged flap; it tends to the piston's 2 in deep water and to kh/2 in shallow)."""
    h, l = depth, hinge_height
    if not 0.0 <= l < h:
        raise ValueError(f"hinge_height = {l:g} m must lie in [0, depth = {h:g} m)")
    kh = k * h
    arm = k * (h - l)
    if kh > 300:                                     # e^{kh} overflow: the ratio's deep-water form
        return 2.0 * (arm - 1.0) / arm
    return 4.0 * math.sinh(kh) * (arm * math.sinh(kh) - math.cosh(kh) + math.cosh(k * l)) / (
        arm * (math.sinh(2 * kh) + 2 * kh))


def group_velocity(period: float, depth: float, gravity: float = 9.81) -> float:
    k = wavenumber(period, depth, gravity)
    omega = 2 * math.pi / period
    kh = k * depth
    n = 0.5 * (1.0 + (2 * kh / math.sinh(2 * kh) if kh < 350 else 0.0))
    return n * omega / k


class PistonMotion:
    """Prescribed paddle displacement and velocity for a target regular wave."""

    kind = "piston"
    wave = "regular"

    @property
    def retreat(self) -> float:
        """The paddle's largest excursion behind its rest position (the bottom runs on under it), m."""
        return 0.5 * self.stroke

    @property
    def advance(self) -> float:
        """The paddle's largest excursion ahead of its rest position, m."""
        return 0.5 * self.stroke

    def __init__(self, period: float, height: float, depth: float, ramp_periods: float = 2.0,
                 gravity: float = 9.81):
        self.period = period
        self.height = height
        self.depth = depth
        self.omega = 2.0 * math.pi / period
        self.k = wavenumber(period, depth, gravity)
        self.kh = self.k * depth
        self.stroke = height / self.transfer()
        self.ramp_time = ramp_periods * period

    def transfer(self) -> float:
        """H/S."""
        return biesel_ratio(self.kh)

    def _ramp(self, t: float) -> tuple[float, float]:
        if self.ramp_time <= 0 or t >= self.ramp_time:
            return 1.0, 0.0
        if t <= 0:
            return 0.0, 0.0
        a = math.pi / self.ramp_time
        return 0.5 * (1.0 - math.cos(a * t)), 0.5 * a * math.sin(a * t)

    def displacement(self, t: float) -> float:
        r, _ = self._ramp(t)
        return r * 0.5 * self.stroke * math.sin(self.omega * t)

    def velocity(self, t: float) -> float:
        r, dr = self._ramp(t)
        a = 0.5 * self.stroke
        return dr * a * math.sin(self.omega * t) + r * a * self.omega * math.cos(self.omega * t)

    def linear_elevation(self, x: float, t: float) -> float:
        """Progressive linear wave ``(H/2) cos(k x - omega t)`` for the paddle's ``(S/2) sin(omega t)``
        (docs/validation/references.md#wave-maker): the crest leaves the paddle when its forward velocity ``(S/2) omega cos(omega t)``
        peaks (in shallow water ``u = (c/h) eta``, in phase).  No ramp, no evanescent modes."""
        return 0.5 * self.height * math.cos(self.k * x - self.omega * t)


class FlapMotion(PistonMotion):
    """A flap hinged ``hinge_height`` above the bottom at x = 0: ``displacement``/``velocity`` are those of
    its face at the still water level, and the paddle turns by ``angle(t) = atan(X(t) / (h - l))``
    (positive: the top moves towards +x)."""

    kind = "flap"

    def __init__(self, period: float, height: float, depth: float, ramp_periods: float = 2.0,
                 gravity: float = 9.81, hinge_height: float = 0.0):
        self.hinge_height = hinge_height
        super().__init__(period, height, depth, ramp_periods, gravity)

    def transfer(self) -> float:
        return flap_ratio(self.k, self.depth, self.hinge_height)

    def angle(self, t: float) -> float:
        return math.atan(self.displacement(t) / (self.depth - self.hinge_height))

    def angular_velocity(self, t: float) -> float:
        arm = self.depth - self.hinge_height
        x = self.displacement(t) / arm
        return self.velocity(t) / arm / (1.0 + x * x)


def jonswap(f, peak_frequency: float, gamma: float = 3.3):
    """The JONSWAP spectrum's shape at frequencies ``f`` (Hz), unnormalised (Hasselmann et al. 1973):
    ``f^-5 exp(-5/4 (f_p / f)^4) gamma^exp(-(f - f_p)^2 / (2 sigma^2 f_p^2))``, sigma 0.07 at and below the
    peak, 0.09 above.  gamma = 1 is the Pierson-Moskowitz spectrum."""

    f = np.asarray(f, dtype=float)
    out = np.zeros_like(f)
    ok = f > 0
    fo = f[ok]
    sigma = np.where(fo <= peak_frequency, 0.07, 0.09)
    peak = np.exp(-((fo - peak_frequency) ** 2) / (2.0 * sigma ** 2 * peak_frequency ** 2))
    out[ok] = fo ** -5.0 * np.exp(-1.25 * (peak_frequency / fo) ** 4) * gamma ** peak
    return out


class IrregularMotion:
    """A paddle making a JONSWAP sea by the random-phase method.

    The frequencies are the multiples ``f_i = i df`` of ``df = (band[1] - band[0]) f_p / components`` from
    the first at or above ``band[0] f_p`` (``components`` of them), so the paddle's motion repeats exactly
    every ``1 / df`` (``repeat_period``).  Component i has the amplitude ``a_i = sqrt(2 S(f_i) df)``, with
    the JONSWAP shape S scaled so that the components carry the target ``m0 = (H_m0 / 4)^2`` (what is left
    out of the band is left out of the target, not lost from it), and a phase ``phi_i`` drawn uniformly
    from ``numpy.random.default_rng(seed)``.  The paddle's motion at the still water level is
    ``X(t) = r(t) sum_i (a_i / R_i) sin(omega_i t + phi_i)``, with ``R_i`` the transfer function H/S of
    component i (Biesel's for a piston, the flap's for a flap, as for regular waves) and r the regular
    wave's half-cosine ramp over ``ramp_periods`` peak periods.  Linear theory's wave is then
    ``eta(x, t) = sum_i a_i cos(k_i x - omega_i t - phi_i)`` (:meth:`linear_elevation`), each component
    the regular wave of its own stroke."""

    wave = "irregular"

    def __init__(self, significant_height: float, peak_period: float, depth: float, gamma: float = 3.3,
                 components: int = 128, band: tuple = (0.5, 2.5), seed: int = 1, ramp_periods: float = 2.0,
                 gravity: float = 9.81, kind: str = "piston", hinge_height: float = 0.0):

        lo, hi = band
        if not (significant_height > 0 and peak_period > 0 and depth > 0 and 0 < lo < 1 < hi and components >= 2):
            raise ValueError("irregular waves need positive H_m0, T_p and depth, band[0] < 1 < band[1] and at "
                             "least two components")
        self.kind, self.hinge_height = kind, hinge_height
        self.height, self.period, self.depth, self.gamma = significant_height, peak_period, depth, gamma
        self.seed, self.band, self.gravity = seed, (lo, hi), gravity
        fp = 1.0 / peak_period
        self.peak_frequency = fp
        self.df = (hi - lo) * fp / components
        first = max(1, int(math.ceil(lo * fp / self.df - 1e-9)))
        self.frequencies = self.df * np.arange(first, first + components)
        self.repeat_period = 1.0 / self.df
        shape = jonswap(self.frequencies, fp, gamma)
        m0 = (significant_height / 4.0) ** 2
        #: S(f) / shape(f): the spectrum's scale, so that the components' variance is m0
        self.scale = m0 / float(np.sum(shape) * self.df)
        self.amplitudes = np.sqrt(2.0 * self.scale * shape * self.df)
        self.phases = np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, components)
        self.omegas = 2.0 * math.pi * self.frequencies
        self.wavenumbers = np.array([wavenumber(1.0 / f, depth, gravity) for f in self.frequencies])
        if kind == "flap":
            ratios = np.array([flap_ratio(k, depth, hinge_height) for k in self.wavenumbers])
        else:
            ratios = np.array([biesel_ratio(k * depth) for k in self.wavenumbers])
        #: each component's stroke amplitude at the still water level (half its stroke), m
        self.stroke_amplitudes = self.amplitudes / ratios
        self.omega = 2.0 * math.pi * fp
        self.k = wavenumber(peak_period, depth, gravity)
        self.kh = self.k * depth
        self.ramp_time = ramp_periods * peak_period
        # the paddle's furthest excursions over one repeat period, 32 samples a period of the highest component
        ts = np.linspace(0.0, self.repeat_period, 32 * (first + components) + 1)
        x = np.sin(np.outer(ts, self.omegas) + self.phases) @ self.stroke_amplitudes
        self._advance, self._retreat = max(0.0, float(x.max())), max(0.0, float(-x.min()))
        #: the paddle's largest excursion range over a repeat period, m
        self.stroke = self._advance + self._retreat

    @property
    def advance(self) -> float:
        """The paddle's largest excursion ahead of its rest position over a repeat period, m."""
        return self._advance

    @property
    def retreat(self) -> float:
        """The paddle's largest excursion behind its rest position over a repeat period, m."""
        return self._retreat

    def spectrum(self, f):
        """The target spectral density S(f), m^2/Hz, zero outside the band."""

        f = np.asarray(f, dtype=float)
        lo, hi = self.band
        inside = (f >= lo * self.peak_frequency - 0.5 * self.df) & (f <= hi * self.peak_frequency + 0.5 * self.df)
        return np.where(inside, self.scale * jonswap(f, self.peak_frequency, self.gamma), 0.0)

    def _ramp(self, t: float) -> tuple[float, float]:
        return PistonMotion._ramp(self, t)

    def displacement(self, t: float) -> float:

        r, _ = self._ramp(t)
        if r == 0.0:
            return 0.0
        return r * float(np.dot(self.stroke_amplitudes, np.sin(self.omegas * t + self.phases)))

    def velocity(self, t: float) -> float:

        r, dr = self._ramp(t)
        if r == 0.0 and dr == 0.0:
            return 0.0
        arg = self.omegas * t + self.phases
        x = float(np.dot(self.stroke_amplitudes, np.sin(arg)))
        v = float(np.dot(self.stroke_amplitudes * self.omegas, np.cos(arg)))
        return dr * x + r * v

    def angle(self, t: float) -> float:
        return FlapMotion.angle(self, t)

    def angular_velocity(self, t: float) -> float:
        return FlapMotion.angular_velocity(self, t)

    def linear_elevation(self, x: float, t):
        """Linear theory's wave at ``x`` (m from the paddle's rest position) and time(s) ``t``: the sum of the
        components' progressive waves, no ramp, no evanescent modes."""

        t = np.asarray(t, dtype=float)
        arg = np.multiply.outer(t, -self.omegas) + (self.wavenumbers * x - self.phases)
        eta = np.cos(arg) @ self.amplitudes
        return float(eta) if eta.ndim == 0 else eta


#: kappa times the distance of the solitary wave's crest from the paddle when the paddle starts
#: (sech^2(3.8) = 0.002: the paddle starts and ends at 0.2 % of its peak speed)
SOLITARY_START = 3.8


class SolitaryMotion:
    """Goring's piston for Boussinesq's solitary wave of height ``H`` in depth ``h``.

    The target wave is ``eta(x, t) = H sech^2(kappa (c (t - t_c) - x))``: its crest passes the paddle's
    rest position x = 0 at ``crest_time`` ``t_c = (3.8 / kappa + S / 2) / c``, so at t = 0 the crest is
    3.8 / kappa behind the paddle at its mid-stroke.  The piston moves with the wave's depth-averaged
    velocity at its own face, ``dX/dt = c eta(X, t) / (h + eta(X, t))``, from X(0) = 0 (integrated here by
    fourth-order Runge-Kutta on 4,000 steps over ``duration``, until the crest is as far ahead of the
    advanced paddle as it was behind it at the start, then held; between the steps a
    cubic Hermite curve through the positions and speeds).  Its stroke tends to
    ``S = 4 sqrt(H h / 3)``; ``stroke`` is the one integrated.  The paddle only advances."""

    kind = "piston"
    wave = "solitary"

    def __init__(self, height: float, depth: float, gravity: float = 9.81, samples: int = 4000):
        if height <= 0 or depth <= 0 or gravity <= 0:
            raise ValueError("height, depth and gravity must be positive")
        self.height, self.depth, self.gravity = height, depth, gravity
        self.kappa = math.sqrt(3.0 * height / (4.0 * depth ** 3))
        self.celerity = math.sqrt(gravity * (depth + height))
        nominal = 4.0 * math.sqrt(height * depth / 3.0)
        self.crest_time = (SOLITARY_START / self.kappa + 0.5 * nominal) / self.celerity
        # until the crest is as far ahead of the advanced paddle as it was behind it at the start
        self.duration = self.crest_time + (SOLITARY_START / self.kappa + 1.5 * nominal) / self.celerity
        self.ramp_time = 0.0

        ts = np.linspace(0.0, self.duration, samples + 1)
        xs = np.zeros_like(ts)
        f = self._paddle_speed
        for i in range(samples):
            t, x, h = ts[i], xs[i], ts[i + 1] - ts[i]
            k1 = f(x, t)
            k2 = f(x + 0.5 * h * k1, t + 0.5 * h)
            k3 = f(x + 0.5 * h * k2, t + 0.5 * h)
            k4 = f(x + h * k3, t + h)
            xs[i + 1] = x + h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0
        self._t, self._x = ts, xs
        self._v = np.array([f(x, t) for x, t in zip(xs, ts)])
        self.stroke = float(xs[-1])

    retreat = 0.0

    @property
    def advance(self) -> float:
        return self.stroke

    def elevation(self, x: float, t: float) -> float:
        """The target wave at ``x`` (m from the paddle's rest position) and ``t``."""
        return self.height / math.cosh(self.kappa * (self.celerity * (t - self.crest_time) - x)) ** 2

    def _paddle_speed(self, x: float, t: float) -> float:
        eta = self.elevation(x, t)
        return self.celerity * eta / (self.depth + eta)

    def arrival(self, x: float) -> float:
        """When the target crest passes ``x``, s."""
        return self.crest_time + x / self.celerity

    def front_arrival(self, x: float) -> float:
        """When the wave's front, ``SOLITARY_START / kappa`` ahead of its crest (sech^2 = 0.002), passes
        ``x``, s."""
        return self.arrival(x) - SOLITARY_START / (self.kappa * self.celerity)

    def displacement(self, t: float) -> float:
        """X(t) by cubic Hermite interpolation of the integrated trajectory and its speed at the nodes
        (so it and :meth:`velocity` agree to the integration's accuracy)."""
        if t <= 0.0:
            return 0.0
        if t >= self.duration:
            return self.stroke
        h = self._t[1] - self._t[0]
        i = min(int(t / h), self._t.size - 2)
        s = (t - self._t[i]) / h
        x0, x1, v0, v1 = self._x[i], self._x[i + 1], self._v[i] * h, self._v[i + 1] * h
        return float((2 * s ** 3 - 3 * s ** 2 + 1) * x0 + (s ** 3 - 2 * s ** 2 + s) * v0
                     + (-2 * s ** 3 + 3 * s ** 2) * x1 + (s ** 3 - s ** 2) * v1)

    def velocity(self, t: float) -> float:
        if t <= 0.0 or t >= self.duration:
            return 0.0
        return self._paddle_speed(self.displacement(t), t)


def synolakis_runup(height: float, depth: float, slope: float) -> dict:
    """Synolakis's (1987) runup of a non-breaking solitary wave on a plane beach of ``slope`` (rise over
    run) from a constant depth: ``R / h = 2.831 sqrt(cot beta) (H / h)^(5/4)``, with his breaking
    criterion ``H / h < 0.818 (cot beta)^(-10/9)`` (the law holds below it)."""
    cot = 1.0 / slope
    limit = 0.818 * cot ** (-10.0 / 9.0)
    return {"runup": depth * 2.831 * math.sqrt(cot) * (height / depth) ** 1.25,
            "breaking_limit_height_ratio": limit, "breaks": height / depth >= limit}


@functools.lru_cache(maxsize=16)
def _solitary_motion(height: float, depth: float, gravity: float) -> SolitaryMotion:
    """One :class:`SolitaryMotion` per wave (its trajectory is integrated once; check, the solver and
    analyze ask for it several times, and nothing changes it after it is made)."""
    return SolitaryMotion(height, depth, gravity)


@functools.lru_cache(maxsize=16)
def _irregular_motion(*args) -> IrregularMotion:
    """One :class:`IrregularMotion` per sea (its excursions are sampled once)."""
    return IrregularMotion(*args)


def paddle_motion(scene) -> PistonMotion:
    """The wave-maker motion of a scene (``wavemaker.type``: piston or flap; ``wavemaker.wave: solitary``
    a :class:`SolitaryMotion`, ``irregular`` an :class:`IrregularMotion`)."""
    w = scene.wavemaker
    if w.wave == "solitary":
        return _solitary_motion(w.height, scene.water.depth, scene.physics.gravity)
    if w.wave == "irregular":
        if w.period is None:
            raise ValueError("irregular waves need wavemaker.period (the peak period)")
        return _irregular_motion(w.height, w.period, scene.water.depth, w.gamma, w.components, tuple(w.band),
                                 w.seed, w.ramp_periods, scene.physics.gravity, w.type, w.hinge_height)
    if w.period is None:
        raise ValueError("regular waves need wavemaker.period")
    if w.type == "flap":
        return FlapMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity,
                          w.hinge_height)
    return PistonMotion(w.period, w.height, scene.water.depth, w.ramp_periods, scene.physics.gravity)


#: gauge spacing, in wavelengths modulo a half, where the two-gauge separation is well conditioned
#: (Goda & Suzuki 1976: 0.05 < dx / L < 0.45; at a multiple of half a wavelength the system is singular)
GODA_SUZUKI_RANGE = (0.05, 0.45)


def bessel_j(n: int, x: float) -> float:
    """``J_n(x)`` from Bessel's integral ``(1/pi) int_0^pi cos(n tau - x sin tau) dtau`` (the trapezoidal
    rule on a periodic integrand: exact to rounding at 512 points for ``|x| < 100``); numpy has no
    Bessel functions and scipy is not a run-time dependency."""
    tau = np.linspace(0.0, math.pi, 513)
    f = np.cos(n * tau - x * np.sin(tau))
    return float((f.sum() - 0.5 * (f[0] + f[-1])) / 512)


def runup_amplification(omega: float, depth: float, slope: float, gravity: float) -> float:
    """Runup amplitude over incident amplitude, ``R / a = 2 / sqrt(J0(chi)^2 + J1(chi)^2)`` with
    ``chi = 2 omega L / sqrt(g h)``, ``L = h / slope`` the beach's horizontal length: the linear
    shallow-water standing wave on a plane beach joined to water of constant depth ``h`` (Keller &
    Keller 1964; the form of Madsen & Fuhrman 2008).  It is 2 at a vertical wall (``L = 0``) and grows
    as ``sqrt(chi)``; the theory needs long waves (``k h`` small) that do not break on the slope."""
    chi = 2.0 * omega * (depth / slope) / math.sqrt(gravity * depth)
    return 2.0 / math.sqrt(bessel_j(0, chi) ** 2 + bessel_j(1, chi) ** 2)


def irregular_arrival(motion, x: float) -> float:
    """When an irregular sea is established at ``x``: the ramp, the travel at the group velocity of the
    frequency below which 90 % of the target's variance lies (the slower, shorter components carry the
    last tenth), and one peak period."""
    cumulative = np.cumsum(motion.amplitudes ** 2)
    f90 = float(motion.frequencies[int(np.searchsorted(cumulative, 0.9 * cumulative[-1]))])

    cg = group_velocity(1.0 / f90, motion.depth, motion.gravity)
    return motion.ramp_time + x / cg + motion.period


def goda_suzuki_resolved(spacing: float, wavenumbers) -> np.ndarray:
    """Where two gauges ``spacing`` m apart separate incident and reflected waves of these wavenumbers:
    ``GODA_SUZUKI_RANGE`` of a wavelength apart, modulo a half."""
    apart = (abs(spacing) * np.asarray(wavenumbers, dtype=float) / (2 * math.pi)) % 0.5
    return (apart >= GODA_SUZUKI_RANGE[0]) & (apart <= GODA_SUZUKI_RANGE[1])


def resolved_variance_fraction(spacing: float, motion) -> float:
    """The share of an irregular sea's target variance in the components that gauges ``spacing`` m apart
    separate (:func:`goda_suzuki_resolved`)."""
    energy = np.asarray(motion.amplitudes, dtype=float) ** 2
    return float(np.sum(energy[goda_suzuki_resolved(spacing, motion.wavenumbers)]) / np.sum(energy))


def reflection_gauge_pairs(gauges, bodies=(), spans=None) -> list:
    """The pairs of gauges (each with an ``x``) with no body between them.  The two-gauge method splits the
    elevation at two points into one wave each way along open water; a body between the gauges (the
    cylinder scene's 0.5 m and 1.6 m gauges either side of the cylinder at 1.0 m) makes its coefficient
    meaningless (1.10 was printed there for a 0.7-s wave).  ``spans``: the bodies' x-intervals where they
    move (:func:`swept_x_spans`), else each body's :func:`body_x_span` about its place."""
    spans = list(spans) if spans is not None else [body_x_span(b) for b in bodies or ()]
    out = []
    for i, a in enumerate(gauges):
        for b in gauges[i + 1:]:
            lo, hi = sorted((a.x, b.x))
            if not any(s0 <= hi and s1 >= lo for s0, s1 in spans):
                out.append((a, b))
    return out
