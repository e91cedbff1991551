"""Linear potential flow about a floating section in water of finite depth (numpy only): a rectangular
box by eigenfunction matching (:class:`FloatingBox`, below), any other hull by hybrid boundary elements
(:class:`FloatingSection`, at the end).

The theory the analyses compare with, for any box the scene can hold: added mass, radiation damping
and wave-exciting loads in sway, heave and roll about any centre of gravity, at any frequency.  The
method is eigenfunction matching (the semi-analytical solution of a rectangular cylinder; e.g. Zheng,
You & Shen 2004, Appl. Ocean Res. 26, 137-153):

* time dependence ``Re{phi e^{-i omega t}}``; ``x`` from the box's centre, ``z`` up from the still
  water, bottom at ``z = -h``, the box ``|x| <= b`` (``b`` half the beam) down to the draft ``z = -d``;
* outside the box, ``phi = sum_n A_n Z_n(z) exp(-kappa_n (x - b))`` (and the mirror on the left), with
  ``Z_0 = cosh k_0 (z + h) / cosh k_0 h``, ``kappa_0 = -i k_0`` (the outgoing progressive wave,
  ``k_0 tanh k_0 h = omega^2 / g``) and ``Z_n = cos k_n (z + h)``, ``kappa_n = k_n`` (the evanescent
  modes, ``k_n tan k_n h = -omega^2 / g``);
* under the box, ``phi = phi_p + sum_m cos(m pi (z + h) / h1) [C_m f_m(x) + D_m g_m(x)]``
  (``h1 = h - d``), ``phi_p`` a polynomial that carries the body bottom's normal velocity;
* the normal velocity on the side walls and the continuity of ``phi`` and ``phi_x`` below them,
  projected on the ``Z_n`` (over the whole depth) and on the ``cos`` modes (over the gap), give a square
  linear system per mode.

Loads: ``p = i omega rho phi``; the generalised normals are ``n_1 = n_x``, ``n_2 = n_z`` and
``n_3 = (x - x_G) n_z - (z - z_G) n_x`` (counter-clockwise roll about G), with ``n`` out of the body;
``-rho Int phi_j n_k dS = a_kj + i b_kj / omega``.  The exciting loads of a wave ``eta = a e^{i(k x -
omega t)}`` travelling towards +x come from the radiation potentials by the Haskind relation, so no
diffraction problem is solved.  Checked against docs/validation/references.md#potential-flow (Capytaine, a boundary-element
solver) for the paper's box in ``tests/unit/theory/test_potential_flow.py``.

**In a wave tank** (``paddle_distance``): a vertical paddle at ``x = -L`` reflects what the body radiates
and scatters towards it, and the far end absorbs (a beach, a sponge).  Between paddle and box
``phi = sum Z_n [B_n exp(kappa_n (x + b)) + E_n exp(-kappa_n (x + L))]``; the paddle's condition
``phi_x = U(z)`` gives ``E_n = q_n B_n - u_n`` (``q_n = exp(-kappa_n (L - b))``, ``u_n`` the paddle's
velocity profile projected on ``Z_n``), so the system keeps its size.  The radiation problems have the
paddle at rest; one more problem, the body held and the paddle moving (a piston, or a flap hinged
``paddle_hinge`` above the bottom), gives the exciting loads directly (Haskind's relation does not hold
with a reflecting wall), normalised by the open-water wave that the same paddle motion makes.  Checked
by Green's theorem between the two kinds of problem (the load on the body from the paddle equals the
load on the paddle from the body's radiation potential), by the paddle's power against the flux that
leaves past the box, and by the open-water wave against Biesel's closed forms.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from taichi_mps.theory.waves import wavenumber

MODES = ("surge", "heave", "roll")       # the scene's names for sway (x), heave (z) and roll


def evanescent_wavenumbers(omega: float, depth: float, gravity: float, count: int) -> np.ndarray:
    """The roots ``k_n`` (n = 1..count) of ``k tan(k h) = -omega^2 / g``, one in each
    ``((n - 1/2) pi / h, n pi / h)`` (bisection, vectorised)."""
    K = omega * omega / gravity
    n = np.arange(1, count + 1, dtype=float)
    lo = (n - 0.5) * math.pi / depth * (1 + 1e-12)
    hi = n * math.pi / depth * (1 - 1e-15)
    f = lambda k: k * np.tan(k * depth) + K                  # noqa: E731  (negative at lo, positive at hi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        neg = f(mid) < 0
        lo = np.where(neg, mid, lo)
        hi = np.where(neg, hi, mid)
    return 0.5 * (lo + hi)


@functools.lru_cache(maxsize=8)
def _legendre(points: int) -> tuple[np.ndarray, np.ndarray]:
    return np.polynomial.legendre.leggauss(points)


def _gauss(a: float, b: float, points: int) -> tuple[np.ndarray, np.ndarray]:
    x, w = _legendre(points)
    return 0.5 * (b - a) * x + 0.5 * (b + a), 0.5 * (b - a) * w


def _cosh_ratio(k, s, top):
    """``cosh(k s) / cosh(k top)`` for ``0 <= s <= top`` without overflow (k >= 0, broadcast)."""
    return np.exp(k * (s - top)) * (1 + np.exp(-2 * k * s)) / (1 + np.exp(-2 * k * top))


def _sinh_cosh_ratio(k, s, top):
    """``sinh(k s) / cosh(k top)`` for ``0 <= s <= top``."""
    return np.exp(k * (s - top)) * (1 - np.exp(-2 * k * s)) / (1 + np.exp(-2 * k * top))


def _sinh_ratio(k, x, top):
    """``sinh(k x) / sinh(k top)`` for ``|x| <= top`` (k > 0)."""
    a = np.abs(x)
    return np.sign(x) * np.exp(k * (a - top)) * (1 - np.exp(-2 * k * a)) / (1 - np.exp(-2 * k * top))


def paddle_profile(z: np.ndarray, depth: float, hinge: float | None) -> np.ndarray:
    """A vertical paddle's horizontal velocity over the depth for a unit velocity at the still water
    level: 1 for a piston (``hinge`` None), growing linearly from a flap's hinge ``hinge`` above the bottom."""
    if hinge is None:
        return np.ones_like(z)
    s = z + depth - hinge
    return np.where(s > 0, s / (depth - hinge), 0.0)


@dataclass
class BoxCoefficients:
    """Per metre of span at one frequency, in the order sway, heave, roll (about G): ``added_mass``
    (3 x 3: kg, kg m, kg m^2), ``damping`` (3 x 3: N s/m ... N m s) and ``exciting`` (3, complex: N/m
    and N m/m per metre of wave amplitude, for a wave travelling towards +x with its crest at the box
    centre at t = 0)."""
    omega: float
    wavenumber: float
    added_mass: np.ndarray
    damping: np.ndarray
    exciting: np.ndarray


class FloatingBox:
    """A surface-piercing box of ``beam`` and ``draft`` in water ``depth`` deep, G at ``(x_g, z_g)``
    from the box's centre line and the still water level (z up).  ``modes``: evanescent and gap modes
    kept in each expansion (60 gives the paper's box to 0.3 % of the converged added inertia; the test
    checks the convergence).  ``paddle_distance``: the box in a tank, a paddle that far from its centre on
    the -x side (the module docstring); ``paddle_hinge``: that paddle a flap hinged so high above the
    bottom (None: a piston).  The tank's coefficients carry ``paddle_loads`` (per unit paddle velocity),
    ``wave_per_paddle_velocity`` (the open-water wave at the box centre), ``transmission`` (the wave that
    leaves past the held box over that one) and the checks ``reciprocal_paddle_loads``, ``paddle_power``
    and ``transmitted_flux``."""

    def __init__(self, beam: float, draft: float, depth: float, x_g: float = 0.0, z_g: float = 0.0,
                 density: float = 1000.0, gravity: float = 9.81, modes: int = 60,
                 paddle_distance: float | None = None, paddle_hinge: float | None = None):
        if paddle_distance is not None and not paddle_distance > 0.5 * beam:
            raise ValueError(f"paddle_distance = {paddle_distance:g} m: the paddle must lie beyond the box's "
                             f"face, more than half the beam ({0.5 * beam:g} m) from its centre")
        if paddle_hinge is not None and not 0.0 <= paddle_hinge < depth:
            raise ValueError(f"paddle_hinge = {paddle_hinge:g} m: a flap's hinge must lie in the water "
                             f"(0 <= hinge < depth = {depth:g} m)")
        if not 0.0 < draft < depth:
            raise ValueError(f"draft = {draft:g} m: the box must pierce the surface and clear the bottom "
                             f"(0 < draft < depth = {depth:g} m)")
        if beam <= 0:
            raise ValueError(f"beam = {beam:g} m must be positive")
        self.b = 0.5 * beam
        #: the waterline's middle, on the box's centre line (as FloatingSection's)
        self.waterline_centre = 0.0
        self.d = draft
        self.h = depth
        self.h1 = depth - draft
        self.x_g = x_g
        self.z_g = z_g
        self.rho = density
        self.g = gravity
        self.N = modes
        self.M = modes
        #: the tank's wave-maker: a vertical paddle ``paddle_distance`` on the box's -x side (from its
        #: centre), a piston, or a flap hinged ``paddle_hinge`` above the bottom; None: open water
        self.paddle_distance = paddle_distance
        self.paddle_hinge = paddle_hinge

    # ------------------------------------------------------------------ the eigenfunction solution
    def coefficients(self, omega: float) -> BoxCoefficients:
        b, d, h, h1, N, M = self.b, self.d, self.h, self.h1, self.N, self.M
        k0 = wavenumber(2 * math.pi / omega, h, self.g)
        k = np.concatenate([[k0], evanescent_wavenumbers(omega, h, self.g, N)])
        kappa = k.astype(complex)
        kappa[0] = -1j * k0
        lam = np.arange(M + 1) * math.pi / h1

        # z quadratures: the wetted side [-d, 0] and the gap [-h, -d]
        q = 8 * (N + M) + 200
        zs, ws = _gauss(-d, 0.0, q)
        zg, wg = _gauss(-h, -d, q)
        xb, wb = _gauss(-b, b, q)

        def Z(z):                                          # (N+1, len(z))
            s = z[None, :] + h
            return np.vstack([_cosh_ratio(k0, s, h), np.cos(k[1:, None] * s)])

        def Y(z):                                          # (M+1, len(z))
            return np.cos(lam[:, None] * (z[None, :] + h))

        zfull, wfull = _gauss(-h, 0.0, q)
        Zn = Z(zfull)
        norm = (Zn * Zn * wfull).sum(axis=1)               # int_{-h}^0 Z_n^2
        Zg, Yg = Z(zg), Y(zg)
        coupling = (Yg[:, None, :] * Zg[None, :, :] * wg).sum(axis=2)     # (M+1, N+1): int_gap Y_m Z_n
        ynorm = np.full(M + 1, 0.5 * h1)
        ynorm[0] = h1
        Zs = Z(zs)

        # interior x-functions at x = +-b: values and derivatives
        f_val = np.ones(M + 1)                              # f_m(+-b) (even)
        f_der = np.zeros(M + 1)                             # f_m'(+b); f_m'(-b) = -f_m'(b)
        g_val = np.ones(M + 1)                              # g_m(+b); g_m(-b) = -g_m(b)
        g_der = np.zeros(M + 1)                             # g_m'(+-b) (even)
        g_val[0], g_der[0] = b, 1.0
        lb = lam[1:] * b
        f_der[1:] = lam[1:] * np.tanh(lb)
        g_der[1:] = lam[1:] / np.tanh(lb)

        # the paddle on the left (see the class docstring): between it and the box,
        # phi = sum Z_n [B_n exp(kappa_n (x + b)) + E_n exp(-kappa_n (x + L))], E_n = q_n B_n - u_n, with
        # q_n = exp(-kappa_n (L - b)) and u_n the paddle's velocity profile projected on Z_n
        tank = self.paddle_distance is not None
        q = np.exp(-kappa * (self.paddle_distance - b)) if tank else np.zeros(N + 1, complex)
        problems = [0, 1, 2] + (["paddle"] if tank else [])

        size = 2 * (N + 1) + 2 * (M + 1)
        iA, iB = 0, N + 1
        iC, iD = 2 * (N + 1), 2 * (N + 1) + M + 1
        potentials = []
        for mode in problems:
            A = np.zeros((size, size), dtype=complex)
            rhs = np.zeros(size, dtype=complex)
            if mode == "paddle":          # the body held, the paddle moving at unit velocity
                u_side = np.zeros_like(zs)
                pp_r = ppx_r = pp_l = ppx_l = np.zeros_like(zg)
                u_n = (self._paddle_profile(zfull) * Zn * wfull).sum(axis=1) / (kappa * norm)
            else:
                u_side = self._side_velocity(mode, zs)                    # phi_x on both side walls
                pp_r, ppx_r = self._particular(mode, b, zg)               # phi_p and phi_p,x at x = +b
                pp_l, ppx_l = self._particular(mode, -b, zg)
                u_n = np.zeros(N + 1, complex)
            row = 0
            # velocity at x = +b over the whole depth, projected on Z_l
            for l in range(N + 1):
                A[row, iA + l] = -kappa[l] * norm[l]
                A[row, iC:iC + M + 1] = -coupling[:, l] * f_der
                A[row, iD:iD + M + 1] = -coupling[:, l] * g_der
                rhs[row] = (u_side * Zs[l] * ws).sum() + (ppx_r * Zg[l] * wg).sum()
                row += 1
            # velocity at x = -b: phi_x = sum B_n kappa_n Z_n
            for l in range(N + 1):
                A[row, iB + l] = kappa[l] * norm[l] * (1 - q[l] ** 2)
                A[row, iC:iC + M + 1] = coupling[:, l] * f_der          # f_m'(-b) = -f_m'(b), moved over
                A[row, iD:iD + M + 1] = -coupling[:, l] * g_der
                rhs[row] = (u_side * Zs[l] * ws).sum() + (ppx_l * Zg[l] * wg).sum() - kappa[l] * norm[l] * u_n[l] * q[l]
                row += 1
            # potential continuity under the walls, projected on Y_m
            for m in range(M + 1):
                A[row, iA:iA + N + 1] = coupling[m, :]
                A[row, iC + m] = -f_val[m] * ynorm[m]
                A[row, iD + m] = -g_val[m] * ynorm[m]
                rhs[row] = (pp_r * Yg[m] * wg).sum()
                row += 1
            for m in range(M + 1):
                A[row, iB:iB + N + 1] = coupling[m, :] * (1 + q ** 2)
                A[row, iC + m] = -f_val[m] * ynorm[m]
                A[row, iD + m] = g_val[m] * ynorm[m]
                rhs[row] = (pp_l * Yg[m] * wg).sum() + coupling[m, :] @ (u_n * q)
                row += 1
            sol = np.linalg.solve(A, rhs)
            b_n = sol[iB:iC]
            # the left face's potential amplitudes: B_n (1 + q_n^2) - u_n q_n (B_n in open water)
            potentials.append((sol[iA:iB], b_n * (1 + q ** 2) - u_n * q, sol[iC:iD], sol[iD:], b_n * q, u_n, b_n))

        # phi_j on the wetted surface: right wall, left wall (exterior expansions), bottom (interior)
        fx = np.vstack([np.ones_like(xb), _cosh_ratio(lam[1:, None], np.abs(xb)[None, :], b)])
        gx = np.vstack([xb, _sinh_ratio(lam[1:, None], xb[None, :], b)])
        y_bottom = np.cos(lam * h1)                              # Y_m(-d) = (-1)^m
        surfaces = []
        for mode, (a_n, b_n, c_m, d_m, _, _, _) in zip(problems, potentials):
            right = a_n @ Zs
            left = b_n @ Zs
            pp_bottom = self._particular_bottom(mode, xb) if mode != "paddle" else np.zeros_like(xb)
            bottom = pp_bottom + (y_bottom * c_m) @ fx + (y_bottom * d_m) @ gx
            surfaces.append((right, left, bottom))

        normals = [self._normals(mode, zs, xb) for mode in range(3)]
        added = np.zeros((3, 3))
        damping = np.zeros((3, 3))
        for j in range(3):
            right, left, bottom = surfaces[j]
            for kk in range(3):
                nr, nl, nb = normals[kk]
                integral = (right * nr * ws).sum() + (left * nl * ws).sum() + (bottom * nb * wb).sum()
                added[kk, j] = -self.rho * integral.real
                damping[kk, j] = -self.rho * omega * integral.imag

        if tank:
            return self._tank_coefficients(omega, k0, added, damping, surfaces, normals, ws, wb, potentials,
                                           Zn, wfull, norm, kappa)
        # Haskind: X_k = -i omega rho Int (phi_I n_k - phi_k dphi_I/dn) dS, incident eta = e^{i(k x - w t)}
        amp = -1j * self.g / omega
        zr = _cosh_ratio(k0, zs + h, h)
        phi_r = amp * zr * np.exp(1j * k0 * b)
        phi_l = amp * zr * np.exp(-1j * k0 * b)
        dn_r = 1j * k0 * phi_r                                    # n = (+1, 0)
        dn_l = -1j * k0 * phi_l                                   # n = (-1, 0)
        phi_b = amp * _cosh_ratio(k0, h1, h) * np.exp(1j * k0 * xb)
        dn_b = -amp * k0 * _sinh_cosh_ratio(k0, h1, h) * np.exp(1j * k0 * xb)     # n = (0, -1)
        exciting = np.zeros(3, dtype=complex)
        for kk in range(3):
            nr, nl, nb = normals[kk]
            right, left, bottom = surfaces[kk]
            integral = (((phi_r * nr - right * dn_r) * ws).sum() + ((phi_l * nl - left * dn_l) * ws).sum()
                        + ((phi_b * nb - bottom * dn_b) * wb).sum())
            exciting[kk] = -1j * omega * self.rho * integral
        return BoxCoefficients(omega, k0, added, damping, exciting)

    def _tank_coefficients(self, omega, k0, added, damping, surfaces, normals, ws, wb, potentials, Zn, wfull,
                           norm, kappa) -> BoxCoefficients:
        """The loads of the paddle-driven problem (the body held), per unit amplitude of the open-water wave
        the same paddle motion makes, with its crest at the box centre: the exciting loads in this tank."""
        right, left, bottom = surfaces[3]
        loads = np.zeros(3, dtype=complex)
        for kk in range(3):
            nr, nl, nb = normals[kk]
            integral = (right * nr * ws).sum() + (left * nl * ws).sum() + (bottom * nb * wb).sum()
            loads[kk] = -1j * omega * self.rho * integral
        # the open-water wave of a unit paddle velocity: phi = A_0 Z_0 exp(i k0 x') (x' from the paddle),
        # i k0 A_0 norm_0 = Int U Z_0, eta = (i omega / g) phi(z = 0), here at the box centre
        a0 = (self._paddle_profile_integral(Zn[0], wfull)) / (1j * k0 * norm[0])
        eta = 1j * omega / self.g * a0 * np.exp(1j * k0 * self.paddle_distance)
        coeff = BoxCoefficients(omega, k0, added, damping, loads / eta)
        coeff.paddle_loads = loads
        coeff.wave_per_paddle_velocity = complex(eta)
        # reciprocity (Green's theorem between a radiation and the paddle problem): the load on the body
        # from the paddle equals -i omega rho Int phi_k U dz on the paddle; kept for the tests
        paddle_side = []
        for kk in range(3):
            _, _, _, _, bq, _, _ = potentials[kk]
            # phi_k at x = -L: sum Z_n (B_n q_n + E_n) = 2 sum B_n q_n Z_n (E_n = q_n B_n, u_n = 0)
            paddle_side.append(-1j * omega * self.rho * self._paddle_profile_integral(2 * bq @ Zn, wfull))
        coeff.reciprocal_paddle_loads = np.array(paddle_side)
        # energy: the paddle's mean power, 1/2 Re{Int p U dz} with p = i omega rho phi at x = -L, against the
        # flux of the wave that leaves on the right, 1/2 rho g c_g |a_T|^2 (per unit paddle velocity)
        a_n, _, _, _, bq, u_n, _ = potentials[3]
        phi_paddle = (2 * bq - u_n) @ Zn
        coeff.paddle_power = 0.5 * (1j * omega * self.rho * self._paddle_profile_integral(phi_paddle, wfull)).real
        a_t = 1j * omega / self.g * a_n[0]
        k0h = k0 * self.h
        c_g = 0.5 * omega / k0 * (1 + 2 * k0h / math.sinh(2 * k0h)) if k0h < 350 else 0.5 * omega / k0
        coeff.transmitted_flux = 0.5 * self.rho * self.g * c_g * abs(a_t) ** 2
        coeff.transmission = abs(a_t / eta)
        #: the potential amplitude of the progressive wave leaving on the right, per unit velocity of sway,
        #: heave and roll (paddle at rest) and per unit amplitude of the paddle's open-water wave (body held)
        coeff.outgoing_right = np.array([p[0][0] for p in potentials[:3]] + [a_n[0] / eta])
        # the free surface between the paddle and the box, per problem (sway, heave, roll per unit velocity;
        # the paddle's per unit amplitude of its open-water wave): eta = (i omega / g) phi(x, 0)
        scale = [1.0, 1.0, 1.0, 1.0 / eta]
        coeff._modes = [(p[0] * sc, p[6] * sc, (p[4] - p[5]) * sc) for p, sc in zip(potentials, scale)]
        coeff._kappa = kappa
        return coeff

    def tank_elevation(self, coeff: BoxCoefficients, x: float, velocities, wave_amplitude: float) -> complex:
        """Complex free-surface elevation at ``x`` (from the box centre; outside the box, on the paddle's
        side or beyond) in the tank: the paddle's wave of open-water amplitude ``wave_amplitude`` with the
        body held, plus what the body's ``velocities`` (complex, sway, heave, roll; ``-i omega xi``)
        radiate.  ``coeff`` from :meth:`coefficients` of a box with ``paddle_distance``."""
        b, L, h = self.b, self.paddle_distance, self.h
        if not (-L <= x <= -b or x >= b):
            raise ValueError(f"x = {x:g} m: on the water outside the box, in [-{L:g}, -{b:g}] or beyond {b:g}")
        kappa = coeff._kappa
        z0 = np.concatenate([[1.0], np.cos(kappa[1:].real * h)])            # Z_n at the still water level
        weights = list(velocities) + [wave_amplitude]
        phi = 0.0
        for (a_n, b_n, e_n), w in zip(coeff._modes, weights):
            if x >= b:
                phi += w * (a_n * z0 * np.exp(-kappa * (x - b))).sum()
            else:
                phi += w * ((b_n * np.exp(kappa * (x + b)) + e_n * np.exp(-kappa * (x + L))) * z0).sum()
        return complex(1j * coeff.omega / self.g * phi)

    def _paddle_profile(self, z: np.ndarray) -> np.ndarray:
        return paddle_profile(z, self.h, self.paddle_hinge)

    def _paddle_profile_integral(self, f: np.ndarray, w: np.ndarray) -> complex:
        """Int_{-h}^0 U(z) f(z) dz on the full-depth quadrature."""
        zfull, _ = _gauss(-self.h, 0.0, w.size)
        return complex((self._paddle_profile(zfull) * f * w).sum())

    # ------------------------------------------------------------------ the body's boundary data
    def _side_velocity(self, mode: int, z: np.ndarray) -> np.ndarray:
        """phi_x on the side walls (both sides): sway 1, heave 0, roll -(z - z_G)."""
        if mode == 0:
            return np.ones_like(z)
        if mode == 1:
            return np.zeros_like(z)
        return -(z - self.z_g)

    def _particular(self, mode: int, x: float, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """phi_p and phi_p,x at ``x`` on the gap: harmonic, phi_z = 0 on the bottom and phi_z = w(x) on the
        body bottom (heave w = 1, roll w = x - x_G)."""
        h, h1 = self.h, self.h1
        s2 = (z + h) ** 2
        if mode == 0:
            return np.zeros_like(z), np.zeros_like(z)
        heave = (s2 - x * x) / (2 * h1), np.full_like(z, -x / h1)
        if mode == 1:
            return heave
        roll = x * s2 / (2 * h1) - x ** 3 / (6 * h1), s2 / (2 * h1) - x * x / (2 * h1)
        return roll[0] - self.x_g * heave[0], roll[1] - self.x_g * heave[1]

    def _particular_bottom(self, mode: int, x: np.ndarray) -> np.ndarray:
        h1 = self.h1
        if mode == 0:
            return np.zeros_like(x)
        heave = (h1 * h1 - x * x) / (2 * h1)
        if mode == 1:
            return heave
        return x * h1 / 2 - x ** 3 / (6 * h1) - self.x_g * heave

    def _normals(self, mode: int, zs: np.ndarray, xb: np.ndarray):
        """Generalised normals (out of the body) on the right wall, the left wall and the bottom."""
        if mode == 0:
            return np.ones_like(zs), -np.ones_like(zs), np.zeros_like(xb)
        if mode == 1:
            return np.zeros_like(zs), np.zeros_like(zs), -np.ones_like(xb)
        right = -(zs - self.z_g)                      # n = (1, 0): (x - x_G) n_z - (z - z_G) n_x
        left = (zs - self.z_g)                        # n = (-1, 0)
        bottom = -(xb - self.x_g)                     # n = (0, -1)
        return right, left, bottom


# ---------------------------------------------------------------------------------------------------------
# Any section: a hybrid boundary-element solution
# ---------------------------------------------------------------------------------------------------------
def _panel_integrals(px, pz, x1, z1, x2, z2):
    """For field points ``(px, pz)`` (shape (P,)) and straight panels from ``(x1, z1)`` to ``(x2, z2)``
    (shape (Q,)): ``Int ln r ds`` and ``Int d(ln r)/dn ds`` over each panel (r from the field point, n the
    panel's normal ``(t_z, -t_x)``, t its direction), in closed form; (P, Q) arrays.  A field point on a
    panel's own line gets the principal value 0 for the second."""
    tx, tz = x2 - x1, z2 - z1
    length = np.hypot(tx, tz)
    tx, tz = tx / length, tz / length
    dx1 = x1[None, :] - px[:, None]
    dz1 = z1[None, :] - pz[:, None]
    u1 = dx1 * tx + dz1 * tz
    u2 = u1 + length
    v = dx1 * tz - dz1 * tx                                 # (panel - point) . n, the same along the panel
    small = np.abs(v) < 1e-12 * length
    vs = np.where(small, 1.0, v)

    def antiderivative(u):
        r2 = u * u + v * v
        with np.errstate(divide="ignore", invalid="ignore"):
            log_part = np.where(r2 > 0, 0.5 * u * np.log(np.where(r2 > 0, r2, 1.0)), 0.0)
        return log_part - u + np.where(small, 0.0, v * np.arctan(u / vs))

    log_integral = antiderivative(u2) - antiderivative(u1)
    angle = np.where(small, 0.0, np.arctan(u2 / vs) - np.arctan(u1 / vs))
    return log_integral, angle


def _graded(a: float, b: float, count: int, ends: str = "both") -> np.ndarray:
    """``count + 1`` points from a to b, closer together at both ends (cosine) or at ``a`` only."""
    s = np.linspace(0.0, 1.0, count + 1)
    if ends == "both":
        s = 0.5 * (1 - np.cos(math.pi * s))
    elif ends == "start":
        s = 1 - np.cos(0.5 * math.pi * s)
    return a + (b - a) * s


class FloatingSection:
    """Linear potential flow about any surface-piercing section in water ``depth`` deep: the same
    coefficients as :class:`FloatingBox` (sway, heave, roll about G; per metre of span) for a hull given
    by its wetted contour, in open water or, with ``paddle_distance``, in a tank.

    ``hull``: vertices (x, z) from the body's reference point (x) and the still water level (z, up), from
    the waterline on the +x side down around the keel to the waterline on the -x side, both ends at
    z = 0 (:meth:`circle` and :meth:`box` make them).  ``x_g, z_g``: G in the same frame.

    The method (a hybrid of a Rankine-source boundary-element inner region and eigenfunction expansions
    outside, after Yeung's hybrid method): the fluid between two vertical lines ``x = -c, +c``
    (``margin`` beyond the waterline, half the depth by default) is bounded by the wetted hull, the free
    surface and those lines; the bottom is carried by the image of ``G = ln r / 2 pi`` in it.  Green's
    identity at each panel's midpoint (constant panels), ``phi_i / 2 = sum_j (phi_j H_ij - q_j G_ij)``,
    with ``q = dphi/dn`` (n out of the fluid): ``-n_k`` on the hull (the body's velocity), ``K phi`` on
    the free surface (``K = omega^2 / g``), and on the vertical lines the exact outgoing condition
    through the expansion ``phi = sum_n A_n Z_n(z) exp(-kappa_n (|x| - c))`` of
    :class:`FloatingBox`: ``A_n`` is the projection of the line's ``phi`` on ``Z_n``, so
    ``q = -sum_n kappa_n A_n Z_n``, a dense map of the line's own values (``modes`` terms).  No
    irregular frequencies: the free surface is discretised, not built into the Green's function.
    Loads as in :class:`FloatingBox` (``-rho Int phi_j n_k dS = a_kj + i b_kj / omega``; in open water
    the exciting loads by Haskind's relation).  ``panels``: on the hull; the free surface and the lines
    get panels of about the same size, at most a 30th of the wavelength.

    **In a tank** (``paddle_distance``, ``paddle_hinge`` as for :class:`FloatingBox`): the left line is the
    wave-maker's paddle at ``x = -paddle_distance``, a wall for the radiation problems (``q = 0``) and,
    for one more problem with the body held, moving at unit velocity (a piston, or a flap hinged
    ``paddle_hinge`` above the bottom); its loads on the body, per unit amplitude of the open-water wave
    that the same paddle makes, are the exciting loads, and the coefficients carry ``transmission``,
    ``outgoing_right`` and :meth:`tank_elevation` as the box's do.  Checked against :class:`FloatingBox`
    for a box, in open water and in the tank (``tests/unit/theory/test_potential_flow.py``)."""

    def __init__(self, hull, depth: float, x_g: float = 0.0, z_g: float = 0.0, density: float = 1000.0,
                 gravity: float = 9.81, panels: int = 160, margin: float | None = None, modes: int | None = None,
                 paddle_distance: float | None = None, paddle_hinge: float | None = None):
        hull = np.asarray(hull, dtype=float)
        if hull.ndim != 2 or hull.shape[1] != 2 or hull.shape[0] < 2:
            raise ValueError("hull: expected a list of at least two (x, z) vertices")
        if abs(hull[0, 1]) > 1e-12 or abs(hull[-1, 1]) > 1e-12 or not hull[0, 0] > hull[-1, 0]:
            raise ValueError("hull: must run from the waterline on the +x side (z = 0) to the waterline on "
                             "the -x side (z = 0)")
        if np.any(hull[1:-1, 1] >= 0.0) and hull.shape[0] > 2:
            raise ValueError("hull: the contour between its waterline ends must lie below the still water")
        if not hull[:, 1].min() > -depth:
            raise ValueError(f"hull: the keel at z = {hull[:, 1].min():g} m must clear the bottom at "
                             f"-{depth:g} m")
        if paddle_distance is not None and not paddle_distance > -hull[-1, 0]:
            raise ValueError(f"paddle_distance = {paddle_distance:g} m: the paddle must lie beyond the hull's "
                             f"waterline ({-hull[-1, 0]:g} m on the -x side)")
        if paddle_hinge is not None and not 0.0 <= paddle_hinge < depth:
            raise ValueError(f"paddle_hinge = {paddle_hinge:g} m: a flap's hinge must lie in the water "
                             f"(0 <= hinge < depth = {depth:g} m)")
        self.hull = hull
        self.h = depth
        self.x_g = x_g
        self.z_g = z_g
        self.rho = density
        self.g = gravity
        self.panels = panels
        #: the waterline: its ends, and half its breadth (the heave stiffness is rho g 2 b)
        self.x_right, self.x_left = float(hull[0, 0]), float(hull[-1, 0])
        self.b = 0.5 * (self.x_right - self.x_left)
        #: the waterline's middle (0 for a symmetric hull): the heave-roll stiffness is about it
        self.waterline_centre = 0.5 * (self.x_right + self.x_left)
        self.d = float(-hull[:, 1].min())
        self.margin = 0.5 * depth if margin is None else margin
        self.modes = modes
        self.paddle_distance = paddle_distance
        self.paddle_hinge = paddle_hinge

    @classmethod
    def circle(cls, radius: float, centre_depth: float, depth: float, **kw) -> "FloatingSection":
        """A circular cylinder of ``radius`` whose centre is ``centre_depth`` below the still water (negative:
        above it), G and x from its centre line; the arc cut at the waterline."""
        if not abs(centre_depth) < radius:
            raise ValueError(f"centre_depth = {centre_depth:g} m: the circle (radius {radius:g} m) must pierce "
                             f"the surface")
        half = math.acos(centre_depth / radius)              # from straight down to the waterline
        n = max(8, int(kw.get("panels", 160)))
        angles = np.linspace(-half, half, n + 1)[::-1]       # +x waterline first (angle from the keel)
        hull = np.column_stack([radius * np.sin(angles), -centre_depth - radius * np.cos(angles)])
        hull[0, 1] = hull[-1, 1] = 0.0
        return cls(hull, depth, **kw)

    @classmethod
    def box(cls, beam: float, draft: float, depth: float, **kw) -> "FloatingSection":
        """The rectangle of :class:`FloatingBox` (the same frame), for comparison."""
        b = 0.5 * beam
        return cls([(b, 0.0), (b, -draft), (-b, -draft), (-b, 0.0)], depth, **kw)

    # ------------------------------------------------------------------ the panels
    def _hull_panels(self):
        """Vertices of the hull's panels: each edge of the contour cut in proportion to its length, graded
        towards its ends (a corner's singular flow); the edges of a fine contour (a circle's) are kept."""
        hull = self.hull
        edges = np.hypot(*np.diff(hull, axis=0).T)
        if hull.shape[0] - 1 >= self.panels:
            return hull
        points = [hull[:1]]
        for (a, b_), length in zip(zip(hull[:-1], hull[1:]), edges):
            count = max(2, int(round(self.panels * length / edges.sum())))
            s = _graded(0.0, 1.0, count)[1:]
            points.append(a[None, :] + s[:, None] * (b_ - a)[None, :])
        return np.vstack(points)

    def _boundary(self, k0: float):
        """Panels of the inner region's boundary, counter-clockwise around the fluid: the right line
        upwards, the free surface leftwards to the hull, the hull, the free surface on to the left line
        (the paddle in a tank), the left line downwards.  Returns (x1, z1, x2, z2, kind) with kind 0 hull,
        1 free surface, 2 right line, 3 left line."""
        h = self.h
        hull = self._hull_panels()
        size = float(np.median(np.hypot(*np.diff(hull, axis=0).T)))
        size = min(2.0 * size, 2 * math.pi / k0 / 30.0, 0.05 * h)
        c_r = self.x_right + self.margin
        c_l = -self.paddle_distance if self.paddle_distance is not None else self.x_left - self.margin
        n_fs = max(8, int(math.ceil(self.margin / size)))
        n_fs_left = max(8, int(math.ceil((self.x_left - c_l) / size)))
        n_side = max(16, int(math.ceil(h / max(size, 0.02 * h))))
        z_side = _graded(0.0, -h, n_side, ends="start")[::-1]          # -h .. 0, fine at the surface
        pieces = [
            (np.full(n_side + 1, c_r), z_side, 2),                                       # right line, up
            (_graded(c_r, self.x_right, n_fs, ends="both"), np.zeros(n_fs + 1), 1),      # free surface
            (hull[:, 0], hull[:, 1], 0),                                                  # hull
            (_graded(self.x_left, c_l, n_fs_left, ends="both"), np.zeros(n_fs_left + 1), 1),
            (np.full(n_side + 1, c_l), z_side[::-1], 3),                                 # left line, down
        ]
        x1, z1, x2, z2, kind = [], [], [], [], []
        for xs, zs, k in pieces:
            x1.append(xs[:-1])
            z1.append(zs[:-1])
            x2.append(xs[1:])
            z2.append(zs[1:])
            kind.append(np.full(xs.size - 1, k))
        return tuple(np.concatenate(a) for a in (x1, z1, x2, z2)) + (np.concatenate(kind),)

    def _paddle_profile(self, z: np.ndarray) -> np.ndarray:
        return paddle_profile(z, self.h, self.paddle_hinge)

    # ------------------------------------------------------------------ the solution
    def coefficients(self, omega: float) -> BoxCoefficients:
        h, g, rho = self.h, self.g, self.rho
        tank = self.paddle_distance is not None
        K = omega * omega / g
        k0 = wavenumber(2 * math.pi / omega, h, g)
        x1, z1, x2, z2, kind = self._boundary(k0)
        xm, zm = 0.5 * (x1 + x2), 0.5 * (z1 + z2)
        length = np.hypot(x2 - x1, z2 - z1)
        nx, nz = (z2 - z1) / length, -(x2 - x1) / length         # out of the fluid
        # influence matrices: the source and its image in the bottom (the image of the field point)
        log_a, ang_a = _panel_integrals(xm, zm, x1, z1, x2, z2)
        log_b, ang_b = _panel_integrals(xm, -2 * h - zm, x1, z1, x2, z2)
        Gm = (log_a + log_b) / (2 * math.pi)
        Hm = (ang_a + ang_b) / (2 * math.pi)
        n = xm.size
        system = (0.5 * np.eye(n) - Hm).astype(complex)
        fs = kind == 1
        system[:, fs] += K * Gm[:, fs]
        # the outgoing lines (the right one; the left one too in open water): q = T phi through the
        # expansion in Z_n
        n_modes = self.modes or int(np.count_nonzero(kind == 2))
        k = np.concatenate([[k0], evanescent_wavenumbers(omega, h, g, n_modes)])
        kappa = k.astype(complex)
        kappa[0] = -1j * k0
        norm = self._mode_norms(k)
        projections = {}
        for side in ((2,) if tank else (2, 3)):
            sel = np.flatnonzero(kind == side)
            za, zb = np.minimum(z1[sel], z2[sel]), np.maximum(z1[sel], z2[sel])
            integral = self._mode_integrals(k, za, zb)                 # (modes, panels): int_panel Z_n dz
            projections[side] = (sel, integral / norm[:, None])       # A_n = projection @ phi_line
            T = -(kappa[:, None] * integral / length[sel][None, :]).T @ (integral / norm[:, None])
            system[:, sel] += Gm[:, sel] @ T
        # the hull's velocity: q = -n_k (n_k out of the body, the fluid's n reversed); in a tank one more
        # problem, the body held and the paddle moving into the fluid (q = -U on the left line)
        hull = kind == 0
        bx, bz = -nx[hull], -nz[hull]
        normals = np.vstack([bx, bz, (xm[hull] - self.x_g) * bz - (zm[hull] - self.z_g) * bx])   # (3, hull)
        q = np.zeros((n, 4 if tank else 3))
        q[hull, :3] = -normals.T
        if tank:
            left = np.flatnonzero(kind == 3)
            za, zb = np.minimum(z1[left], z2[left]), np.maximum(z1[left], z2[left])
            zq, wq = _legendre(8)
            zz = 0.5 * (zb - za)[:, None] * zq[None, :] + 0.5 * (zb + za)[:, None]
            q[left, 3] = -(self._paddle_profile(zz) * wq[None, :]).sum(axis=1) / 2   # the panel's mean
        phi = np.linalg.solve(system, (-Gm @ q).astype(complex))          # (panels, problems)
        phi_hull = phi[hull]
        weights = length[hull]
        integral = (normals * weights) @ phi_hull[:, :3]               # [k, j] = Int phi_j n_k dS
        added = -rho * integral.real
        damping = -rho * omega * integral.imag
        sel, projection = projections[2]
        outgoing = projection @ phi[sel]                               # A_n on the right, per problem
        if not tank:
            # Haskind: X_k = -i omega rho Int (phi_I n_k - phi_k dphi_I/dn) dS, incident eta = e^{i(k x - w t)}
            amp = -1j * g / omega
            xs, zs = xm[hull], zm[hull]
            phi_i = amp * _cosh_ratio(k0, zs + h, h) * np.exp(1j * k0 * xs)
            dphi_dx = 1j * k0 * phi_i
            dphi_dz = amp * k0 * _sinh_cosh_ratio(k0, zs + h, h) * np.exp(1j * k0 * xs)
            dn = dphi_dx * bx + dphi_dz * bz
            exciting = np.array([-1j * omega * rho * ((phi_i * normals[m] - phi_hull[:, m] * dn) * weights).sum()
                                 for m in range(3)])
            coeff = BoxCoefficients(omega, k0, added, damping, exciting)
        else:
            loads = -1j * omega * rho * (normals * weights) @ phi_hull[:, 3]
            # the open-water wave of a unit paddle velocity at the body's reference point (FloatingBox's)
            zfull, wfull = _gauss(-h, 0.0, 400)
            z0 = _cosh_ratio(k0, zfull + h, h)
            a0 = (self._paddle_profile(zfull) * z0 * wfull).sum() / (1j * k0 * norm[0])
            eta = 1j * omega / g * a0 * np.exp(1j * k0 * self.paddle_distance)
            coeff = BoxCoefficients(omega, k0, added, damping, loads / eta)
            coeff.paddle_loads = loads
            coeff.wave_per_paddle_velocity = complex(eta)
            coeff.transmission = abs(1j * omega / g * outgoing[0, 3] / eta)
            # energy: the paddle's mean power, 1/2 Re{Int p U dz} (p = i omega rho phi on the paddle), against
            # the flux of the wave leaving on the right, 1/2 rho g c_g |a_T|^2 (per unit paddle velocity)
            coeff.paddle_power = 0.5 * (1j * omega * rho * (phi[left, 3] * -q[left, 3] * length[left]).sum()).real
            k0h = k0 * h
            c_g = 0.5 * omega / k0 * (1 + 2 * k0h / math.sinh(2 * k0h)) if k0h < 350 else 0.5 * omega / k0
            coeff.transmitted_flux = 0.5 * rho * g * c_g * abs(1j * omega / g * outgoing[0, 3]) ** 2
            scale = np.array([1.0, 1.0, 1.0, 1.0 / eta])
            # the progressive wave's potential amplitude on the right, referred to x = +b as the box's
            shift = np.exp(-1j * k0 * (self.x_right + self.margin - self.b))
            coeff.outgoing_right = outgoing[0] * scale * shift
            coeff._surface = (xm[fs], phi[fs] * scale[None, :])
            coeff._line = (self.x_right + self.margin, outgoing * scale[None, :], kappa, k)
        coeff.panels = n
        return coeff

    def tank_elevation(self, coeff: BoxCoefficients, x: float, velocities, wave_amplitude: float) -> complex:
        """Complex free-surface elevation at ``x`` (from the body's reference point, on the water outside the
        body) in the tank, as :meth:`FloatingBox.tank_elevation`: the paddle's wave of open-water amplitude
        ``wave_amplitude`` with the body held plus what the body's ``velocities`` (sway, heave, roll)
        radiate; between the panels' midpoints linearly, past the right line by its expansion."""
        L = self.paddle_distance
        if not (-L <= x <= self.x_left or x >= self.x_right):
            raise ValueError(f"x = {x:g} m: on the water outside the body, in [-{L:g}, {self.x_left:g}] or "
                             f"beyond {self.x_right:g}")
        weights = np.array(list(velocities) + [wave_amplitude], dtype=complex)
        c, amplitudes, kappa, k = coeff._line
        if x >= c:
            z0 = np.concatenate([[1.0], np.cos(k[1:] * self.h)])      # Z_n at the still water level
            phi = (z0[:, None] * amplitudes * np.exp(-kappa * (x - c))[:, None]).sum(axis=0) @ weights
        else:
            xs, values = coeff._surface
            side = xs >= self.x_right if x >= self.x_right else xs <= self.x_left
            order = np.argsort(xs[side])
            xs_side, total = xs[side][order], (values[side] @ weights)[order]
            phi = np.interp(x, xs_side, total.real) + 1j * np.interp(x, xs_side, total.imag)
        return complex(1j * coeff.omega / self.g * phi)

    def _mode_integrals(self, k, za, zb):
        """``Int_za^zb Z_n dz`` for each mode (rows) and panel (columns); Z_0 = cosh k0 (z + h) / cosh k0 h."""
        h = self.h
        k0 = k[0]
        out = np.empty((k.size, za.size))
        out[0] = (_sinh_cosh_ratio(k0, zb + h, h) - _sinh_cosh_ratio(k0, za + h, h)) / k0
        out[1:] = (np.sin(k[1:, None] * (zb + h)) - np.sin(k[1:, None] * (za + h))) / k[1:, None]
        return out

    def _mode_norms(self, k):
        h = self.h
        k0 = k[0]
        k0h = k0 * h
        # int cosh^2 k0 (z + h) dz / cosh^2 k0 h = (h / 2 + sinh(2 k0 h) / (4 k0)) / cosh^2 k0 h
        first = (0.5 * h / math.cosh(k0h) ** 2 + 0.5 * math.tanh(k0h) / k0) if k0h < 350 else 0.5 / k0
        rest = 0.5 * h + np.sin(2 * k[1:] * h) / (4 * k[1:])
        return np.concatenate([[first], rest])
