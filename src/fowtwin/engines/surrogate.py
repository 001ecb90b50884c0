"""The built-in surrogate engine: a linear time-domain model of the same platform (DESIGN §3).

State ``s = [q, qdot, xi]`` with generalised coordinates ``q = [x, z, theta, u1, u2, u3]``
(surge, heave, pitch of the hull about its static equilibrium and the TMD strokes relative to
the hull) and the radiation-memory states ``xi``::

    (M_rb + A_inf) q'' + (B_lin + B_drag + B_tmd(t)) q' + (K_hull + K_tmd(t)) q
        = F1(t) + F2(t) - C_r xi ,      xi' = A_r xi + B_r q'_hull

The TMD spring and damper only add diagonal terms, so the mass matrix is constant. Wave loads
are inputs computed from the elevation record: first order from WAMIT's ``.3`` by FFT and the
second-order difference-frequency force from the full ``.12d`` QTF. HydroDyn's quadratic drag
``AddBQuad`` is linearised stochastically per case (``B_eq = sqrt(8/pi) sigma_v BQ``).

Time integration is the exact first-order-hold discretisation of each interval of constant K
and C, in modal form (independent one-pole recursions, evaluated block-wise). With constant K
and C per case, :func:`simulate_constant` solves the same linear model in the frequency domain
for many parameter sets at once (the periodic steady state of the same equations).

Public API: :func:`simulate`, :func:`simulate_batch`, :func:`simulate_constant`,
:func:`load_model`, :func:`wave_forces`.
"""

from __future__ import annotations

import hashlib
import logging
from collections import OrderedDict
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import numpy as np
import scipy.fft
import xarray as xr

from fowtwin import __version__
from fowtwin.engines import CHANNELS, TMDS, Case

__all__ = [
    "SurrogateModel",
    "load_model",
    "rao",
    "simulate",
    "simulate_batch",
    "simulate_constant",
    "wave_forces",
]

logger = logging.getLogger(__name__)

ENGINE = "surrogate"

#: What ``fidelity: simplified`` changes (stored in the output attrs).
FIDELITY_NOTES = {
    "full": "rigid 3-DOF hull + 3 TMDs, first- and second-order wave forces",
    "simplified": (
        "same equations as full (the surrogate is already the rigid-body model that the "
        "study's simplified OpenFAST model reduces to; second-order forces are kept because "
        "they set the pitch resonance the lookup optimises)"
    ),
}

_N_HULL = 3
_N_TMD = len(TMDS)
_N_Q = _N_HULL + _N_TMD


# --------------------------------------------------------------------------------------
# model
# --------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class SurrogateModel:
    """NumPy view of a model dataset from :func:`fowtwin.model.build_model`.

    Use :func:`load_model` to create one; it is immutable and caches derived matrices.
    """

    ds: xr.Dataset

    @cached_property
    def hash(self):
        return str(self.ds.attrs.get("model_hash", "unknown"))

    @cached_property
    def version(self):
        """``engine_version`` string: fowtwin version + model hash."""
        return f"{__version__}+model.{self.hash}"

    def _v(self, name):
        return np.asarray(self.ds[name].values, dtype=float)

    @cached_property
    def g(self):
        return float(self.ds["gravity"])

    @cached_property
    def m_tmd(self):
        return self._v("tmd_mass")

    @cached_property
    def x_tmd(self):
        return self._v("tmd_x")

    @cached_property
    def v_tmd(self):
        """Hull vertical displacement at TMD column i per hull DOF: (3 tmd, 3 dof)."""
        return np.stack([np.array([0.0, 1.0, -x]) for x in self.x_tmd])

    @cached_property
    def mass_hull(self):
        """Hull mass incl. locked TMD masses, A_inf and mooring-line inertia (3x3)."""
        return (
            self._v("mass_matrix")
            + self._v("added_mass_inf")
            + self._v("mooring_added_mass")
        )

    @cached_property
    def mass(self):
        """6x6 mass matrix in (surge, heave, pitch, u1, u2, u3)."""
        m = np.zeros((_N_Q, _N_Q))
        m[:3, :3] = self.mass_hull
        for i in range(_N_TMD):
            m[:3, 3 + i] = m[3 + i, :3] = self.m_tmd[i] * self.v_tmd[i]
            m[3 + i, 3 + i] = self.m_tmd[i]
        return m

    @cached_property
    def mass_inv(self):
        return np.linalg.inv(self.mass)

    @cached_property
    def mass_locked_inv(self):
        return np.linalg.inv(self.mass_hull)

    @cached_property
    def stiffness_hull(self):
        return self._v("restoring_stiffness")

    @cached_property
    def damping_hull(self):
        """Linear hull damping without drag: AddBLin + mooring-line damping (3x3)."""
        return self._v("linear_damping") + self._v("mooring_damping")

    @cached_property
    def bquad(self):
        return self._v("quadratic_damping")

    @cached_property
    def radiation(self):
        return self._v("radiation_A"), self._v("radiation_B"), self._v("radiation_C")

    @cached_property
    def radiation_modal(self):
        a, b, c = self.radiation
        lam, vec = np.linalg.eig(a)
        return lam, c @ vec, np.linalg.solve(vec, b)

    def radiation_kernel(self, omega):
        """Memory transfer ``K(i w) = C (i w - A)^-1 B`` on ``omega`` -> (n, 3, 3)."""
        lam, cv, vb = self.radiation_modal
        d = 1.0 / (1j * np.asarray(omega)[:, None] - lam[None, :])
        outer = (cv.T[:, :, None] * vb[:, None, :]).reshape(lam.size, -1)  # (m, 3*3)
        return (d @ outer).reshape(d.shape[0], cv.shape[0], vb.shape[1])

    @cached_property
    def equilibrium(self):
        return self._v("equilibrium")

    @cached_property
    def excitation(self):
        return self._v("excitation_omega"), self._v("excitation_re") + 1j * self._v(
            "excitation_im"
        )

    @cached_property
    def qtf(self):
        w = self._v("qtf_omega1")
        t = self._v("qtf_re") + 1j * self._v("qtf_im")
        return w, t

    @cached_property
    def tower(self):
        return (
            float(self.ds["twr_S"]),
            float(self.ds["twr_Sx"]),
            float(self.ds["twr_J"]),
        )

    @cached_property
    def diff_cutoff(self):
        hi = float(self.ds["diff_cutoff_high"])
        return float(self.ds["diff_cutoff_low"]), (hi if hi > 0 else np.inf)


_MODEL_CACHE: OrderedDict = OrderedDict()


def load_model(model):
    """A :class:`SurrogateModel` from a path, a dataset or a model (cached by hash/path).

    Parameters
    ----------
    model : str, path-like, xarray.Dataset or SurrogateModel
        ``results/model/surrogate.nc`` or the dataset of :func:`fowtwin.model.build_model`.

    Returns
    -------
    SurrogateModel

    Raises
    ------
    TypeError
        For any other type.
    """
    if isinstance(model, SurrogateModel):
        return model
    if isinstance(model, (str, Path)):
        key = ("path", str(Path(model).resolve()), Path(model).stat().st_mtime_ns)
        if key not in _MODEL_CACHE:
            from fowtwin.io import read_dataset

            ds = read_dataset(model, required=("mass_matrix", "radiation_A", "qtf_re"))
            _MODEL_CACHE[key] = SurrogateModel(ds)
    elif isinstance(model, xr.Dataset):
        key = ("ds", id(model), model.attrs.get("model_hash"))
        if key not in _MODEL_CACHE:
            _MODEL_CACHE[key] = SurrogateModel(model)
    else:
        raise TypeError(
            f"model must be a path to surrogate.nc, an xarray.Dataset or a SurrogateModel, "
            f"got {type(model).__name__}"
        )
    _MODEL_CACHE.move_to_end(key)
    while len(_MODEL_CACHE) > 8:
        _MODEL_CACHE.popitem(last=False)
    return _MODEL_CACHE[key]


# --------------------------------------------------------------------------------------
# wave forces
# --------------------------------------------------------------------------------------
_GRID_CACHE: OrderedDict = OrderedDict()
_FORCE_CACHE: OrderedDict = OrderedDict()


def _lru(cache, key, make, size=8):
    if key in cache:
        cache.move_to_end(key)
        return cache[key]
    value = make()
    cache[key] = value
    while len(cache) > size:
        cache.popitem(last=False)
    return value


def _hat_basis(nodes, x):
    """Linear-interpolation weights (len(nodes), len(x)): ``f(x) = sum_a f_a phi_a(x)``."""
    phi = np.zeros((nodes.size, x.size))
    i = np.clip(np.searchsorted(nodes, x, side="right") - 1, 0, nodes.size - 2)
    t = (x - nodes[i]) / (nodes[i + 1] - nodes[i])
    cols = np.arange(x.size)
    phi[i, cols] = 1.0 - t
    phi[i + 1, cols] = t
    return phi


def _qtf_plan(m, n, dt):
    """Record-grid data of the difference-frequency sum, cached by (model, n, dt).

    Bins ``k_lo..k_hi`` of the record inside the QTF's frequency range, the largest
    difference bin ``j_max`` (``WvHiCOffD``), the difference bins kept (``WvLowCOffD``)
    and the hat basis of the QTF's frequency nodes on those bins.
    """

    def make():
        dw = 2 * np.pi / (n * dt)
        w_q, _ = m.qtf
        lo, hi = m.diff_cutoff
        k_lo = max(1, int(np.ceil(w_q[0] / dw - 1e-9)))
        k_hi = min(n // 2 - 1, int(np.floor(w_q[-1] / dw + 1e-9)))
        if k_hi <= k_lo:
            return None
        j_max = min(int(np.floor(min(hi, w_q[-1] - w_q[0]) / dw + 1e-9)), k_hi - k_lo)
        j = np.arange(j_max + 1)
        keep = (j * dw >= lo) | (j == 0)
        phi = _hat_basis(w_q, np.arange(k_lo, k_hi + 1) * dw)
        n_fft = scipy.fft.next_fast_len(k_hi - k_lo + 1 + j_max)
        return k_lo, k_hi, j_max, keep, phi, n_fft

    return _lru(_GRID_CACHE, ("qtf", m.hash, n, round(dt, 12)), make, size=4)


def _difference_sum(m, a, plan):
    """``H_J = sum_K A_{J+K} A_K* T(w_{J+K}, w_K)`` for J = 0..j_max, (j_max + 1, 3).

    T is the QTF interpolated bilinearly between its nodes, ``T(w1, w2) = sum_ab
    phi_a(w1) T_ab phi_b(w2)``, so ``H_J = sum_ab T_ab sum_K P_a[J+K] P_b[K]*`` with
    ``P_a[K] = phi_a(w_K) A_K``: cross-correlations, evaluated by FFT. Equal to summing
    over the interpolated (J, K) grid, at a fraction of the cost.
    """
    k_lo, k_hi, j_max, keep, phi, n_fft = plan
    _w, t = m.qtf
    p = phi * a[k_lo : k_hi + 1][None, :]
    f = scipy.fft.fft(p, n=n_fft, axis=1)  # (nodes, n_fft)
    fc = np.conj(f)
    h = np.empty((j_max + 1, _N_HULL), complex)
    for d in range(_N_HULL):
        g = np.ascontiguousarray(t[:, :, d]) @ fc
        h[:, d] = scipy.fft.ifft((f * g).sum(axis=0))[: j_max + 1]
    return h * keep[:, None]


def _force_spectrum(m, eta, dt, second_order):
    """rfft-scaled spectrum (n//2+1, 3) of the hull wave forces of a record."""
    n = eta.size
    y = np.fft.rfft(eta)
    w = 2 * np.pi * np.fft.rfftfreq(n, dt)
    w_x, x = m.excitation
    xi = np.empty((w.size, _N_HULL), complex)
    for d in range(_N_HULL):
        xi[:, d] = np.interp(w, w_x, x[:, d].real) + 1j * np.interp(
            w, w_x, x[:, d].imag
        )
    xi[w > w_x[-1]] = 0.0
    spec = xi * y[:, None]
    if second_order:
        plan = _qtf_plan(m, n, dt)
        if plan is not None:
            j_max = plan[2]
            h = _difference_sum(m, 2.0 * y / n, plan)
            spec2 = np.zeros_like(spec)
            spec2[0] = n * h[0].real  # mean drift: sum |A_k|^2 Re T_kk
            spec2[1 : j_max + 1] = n * h[1:]
            spec = spec + spec2
    return spec


def wave_forces(elevation, *, model, dt=None, second_order=True):
    """Hull wave forces (surge force, heave force, pitch moment) from an elevation record.

    ``F1 = IFFT(X(w) FFT(eta))`` with X interpolated linearly (zero above WAMIT's highest
    frequency, held at the lowest below it), plus ``F2(t) = sum_k |A_k|^2 Re T_kk
    + 2 Re sum_J H_J e^{i mu_J t}``, ``H_J = sum_K A_{J+K} A_K* T(w_{J+K}, w_K)``,
    ``A_k = 2 rfft(eta)_k / n``, with difference frequencies up to ``WvHiCOffD``.

    Parameters
    ----------
    elevation : xarray.DataArray
        ``Wave1Elev`` on a uniform ``time`` from 0. [m]
    model : path, Dataset or SurrogateModel
        The surrogate model.
    dt : float, optional
        Output step [s] (spectral evaluation); default the record's step.
    second_order : bool
        Include the difference-frequency force.

    Returns
    -------
    xarray.DataArray
        ``wave_force`` on (``time``, ``dof``) [N, N, N m].
    """
    m = load_model(model)
    t = elevation["time"].values
    dt_e = float(t[1] - t[0])
    dt = dt_e if dt is None else float(dt)
    f = _forces_on_grid(m, np.asarray(elevation.values, float), dt_e, dt, second_order)
    time = np.arange(f.shape[0]) * dt
    keep = time <= t[-1] + 1e-9
    return xr.DataArray(
        f[keep],
        dims=("time", "dof"),
        coords={"time": time[keep], "dof": ["surge", "heave", "pitch"]},
        name="wave_force",
        attrs={
            "units": "N or N m",
            "long_name": "hull wave force (surge, heave, pitch)",
        },
    )


def _fine_n(n, dt_e, dt):
    ratio = n * dt_e / dt
    n_f = int(round(ratio))
    if abs(ratio - n_f) > 1e-6 * max(1.0, ratio):
        raise ValueError(
            f"case dt = {dt} s must divide the elevation record length {n * dt_e} s "
            f"(record step {dt_e} s) into whole steps"
        )
    return n_f


def _record_key(m, eta, dt_e, dt, second_order):
    h = hashlib.sha1(np.ascontiguousarray(eta).tobytes()).hexdigest()
    return (m.hash, h, eta.size, round(dt_e, 12), round(dt, 12), bool(second_order))


def _forces_on_grid(m, eta, dt_e, dt, second_order):
    def make():
        spec = _force_spectrum(m, eta, dt_e, second_order)
        n_f = _fine_n(eta.size, dt_e, dt)
        return np.fft.irfft(spec, n=n_f, axis=0) * (n_f / eta.size), spec

    return _lru(
        _FORCE_CACHE, _record_key(m, eta, dt_e, dt, second_order), make, size=6
    )[0]


def _spectrum_cached(m, eta, dt_e, dt, second_order):
    _forces_on_grid(m, eta, dt_e, dt, second_order)
    return _FORCE_CACHE[_record_key(m, eta, dt_e, dt, second_order)][1]


# --------------------------------------------------------------------------------------
# frequency-domain solution and drag linearisation
# --------------------------------------------------------------------------------------
def _base_impedance(m, w):
    """Hull impedance without drag and TMD springs, cached per frequency grid."""

    def make():
        kr = m.radiation_kernel(w)  # (nw, 3, 3)
        return (
            -(w**2)[:, None, None] * m.mass_hull
            + 1j * w[:, None, None] * (m.damping_hull + kr)
            + m.stiffness_hull
        )

    key = ("z0", m.hash, hashlib.sha1(np.ascontiguousarray(w).tobytes()).hexdigest())
    return _lru(_GRID_CACHE, key, make, size=8)


def _hull_impedance(m, w, stiffness, damping, b_drag, locked=False):
    """Condensed hull impedance Z (P, nw, 3, 3) and TMD factors r = u / (v q) (P, nw, 3).

    The TMD rows are eliminated: ``u_i = r_i v_i.q`` with ``r_i = w^2 m_i / (K_i - w^2 m_i
    + i w C_i)`` and ``v_i = (0, 1, -x_i)``, which adds ``-w^2 m_i r_i v_i v_i^T`` to Z.
    ``locked``: TMDs rigidly fixed to the hull (their mass is in the hull mass), r = 0.
    """
    w2 = w**2
    z0 = _base_impedance(m, w)
    z = np.broadcast_to(z0, (stiffness.shape[0],) + z0.shape).copy()
    z += 1j * w[None, :, None, None] * b_drag[:, None, :, :]
    if locked:
        return z, np.zeros(z.shape[:2] + (_N_TMD,))
    zt = (
        stiffness[:, None, :]
        - w2[None, :, None] * m.m_tmd
        + 1j * w[None, :, None] * damping[:, None, :]
    )
    r = w2[None, :, None] * m.m_tmd / zt
    g = r * (w2[:, None] * m.m_tmd)[None]
    x = m.x_tmd
    z[..., 1, 1] -= g.sum(-1)
    z[..., 1, 2] += g @ x
    z[..., 2, 1] += g @ x
    z[..., 2, 2] -= g @ (x**2)
    return z, r


def _solve3(z, f):
    """Solve batched 3x3 systems ``z q = f`` by cofactors; z (..., 3, 3), f (..., 3)."""
    a, b, c = z[..., 0, 0], z[..., 0, 1], z[..., 0, 2]
    d, e, h = z[..., 1, 0], z[..., 1, 1], z[..., 1, 2]
    g, k, i = z[..., 2, 0], z[..., 2, 1], z[..., 2, 2]
    c00, c01, c02 = e * i - h * k, h * g - d * i, d * k - e * g
    det = a * c00 + b * c01 + c * c02
    f0, f1, f2 = f[..., 0], f[..., 1], f[..., 2]
    q0 = c00 * f0 + (c * k - b * i) * f1 + (b * h - c * e) * f2
    q1 = c01 * f0 + (a * i - c * g) * f1 + (c * d - a * h) * f2
    q2 = c02 * f0 + (b * g - a * k) * f1 + (a * e - b * d) * f2
    return np.stack([q0, q1, q2], axis=-1) / det[..., None]


def _solve_fd(m, w, spec, stiffness, damping, b_drag, locked=False):
    z, r = _hull_impedance(m, w, stiffness, damping, b_drag, locked)
    q = _solve3(z, np.broadcast_to(spec, z.shape[:2] + (3,)))
    u = r * (q[..., 1, None] - q[..., 2, None] * m.x_tmd)
    return q, u


def _linearise_drag(
    m, w, spec, n, stiffness, damping, *, locked=False, n_iter=30, rtol=1e-4
):
    """Stochastic linearisation of AddBQuad for each parameter set: B_eq (P, 3, 3).

    Fixed-point iteration on the velocity standard deviations ``sigma_v`` from zero drag
    (the map is a contraction here: typically 5-8 iterations to ``rtol``); a component whose
    correction grows is relaxed (geometric mean). Each set stops at its own convergence, so
    its result does not depend on the other sets of the batch.
    """
    p = stiffness.shape[0]
    if not np.any(m.bquad):
        return np.zeros((p, 3, 3)), np.zeros((p, 3))
    coef = np.sqrt(8.0 / np.pi)
    z_base, _r = _hull_impedance(m, w, stiffness, damping, np.zeros((p, 3, 3)), locked)
    f = np.broadcast_to(spec, z_base.shape[:2] + (3,))
    iw = 1j * w[None, :, None, None]
    sigma = np.zeros((p, 3))
    step = np.full((p, 3), np.inf)
    active = np.arange(p)
    for it in range(n_iter):
        b_eq = coef * m.bquad[None, :, :] * sigma[active, None, :]
        q = _solve3(z_base[active] + iw * b_eq[:, None, :, :], f[active])
        s_new = np.sqrt(2.0 * np.sum(np.abs(w[None, :, None] * q) ** 2, axis=1)) / n
        new_step = s_new - sigma[active]
        grow = np.abs(new_step) > np.abs(step[active])
        upd = np.where(grow & (it > 0), np.sqrt(sigma[active] * s_new), s_new)
        done = np.all(np.abs(new_step) <= rtol * np.maximum(s_new, 1e-12), axis=1)
        sigma[active] = upd
        step[active] = new_step
        active = active[~done]
        if active.size == 0:
            break
    return coef * m.bquad[None, :, :] * sigma[:, None, :], sigma


def rao(omega, stiffness, damping, *, model, drag_damping=None, locked=False):
    """Frequency-domain response per unit wave amplitude (first order) of the linear model.

    Parameters
    ----------
    omega : array (n,)
        Wave frequencies [rad s-1], > 0.
    stiffness, damping : array (3,)
        Constant TMD K [N m-1] and C [N s m-1].
    model : path, Dataset or SurrogateModel
    drag_damping : array (3, 3), optional
        Linearised AddBQuad damping (default none).
    locked : bool
        TMDs locked to the hull.

    Returns
    -------
    (hull, stroke) : complex arrays (n, 3)
        Surge [m/m], heave [m/m], pitch [rad/m] and TMD strokes [m/m], convention
        ``Re{RAO e^{i w t}}`` relative to the elevation at the PRP.
    """
    m = load_model(model)
    w = np.atleast_1d(np.asarray(omega, float))
    w_x, x = m.excitation
    xi = np.stack(
        [
            np.interp(w, w_x, x[:, d].real) + 1j * np.interp(w, w_x, x[:, d].imag)
            for d in range(_N_HULL)
        ],
        axis=1,
    )
    k = np.asarray(stiffness, float)[None]
    c = np.asarray(damping, float)[None]
    b = np.zeros((1, 3, 3)) if drag_damping is None else np.asarray(drag_damping)[None]
    q, u = _solve_fd(m, w, xi, k, c, b, locked)
    return q[0], u[0]


# --------------------------------------------------------------------------------------
# state space and exact modal discretisation
# --------------------------------------------------------------------------------------
def _state_space(m, stiffness, damping, b_drag):
    """Continuous (A, B) of one parameter set; B maps generalised forces (6) to state."""
    a, b = _state_space_batch(m, stiffness[None], damping[None], b_drag[None])
    return a[0], b


def _state_space_batch(m, stiffness, damping, b_drag):
    """Continuous state matrices of P parameter sets: A (P, n, n) and the shared B (n, 6).

    stiffness, damping : (P, 3) TMD K [N m-1] and C [N s m-1]; b_drag : (P, 3, 3).
    """
    a_r, b_r, c_r = m.radiation
    nr = a_r.shape[0]
    n = 2 * _N_Q + nr
    p = stiffness.shape[0]
    tmd = np.arange(3, _N_Q)
    k6 = np.zeros((p, _N_Q, _N_Q))
    b6 = np.zeros((p, _N_Q, _N_Q))
    k6[:, :3, :3] = m.stiffness_hull
    b6[:, :3, :3] = m.damping_hull + b_drag
    k6[:, tmd, tmd] = stiffness
    b6[:, tmd, tmd] = damping
    minv = m.mass_inv
    a = np.zeros((p, n, n))
    a[:, :_N_Q, _N_Q : 2 * _N_Q] = np.eye(_N_Q)
    a[:, _N_Q : 2 * _N_Q, :_N_Q] = -minv @ k6
    a[:, _N_Q : 2 * _N_Q, _N_Q : 2 * _N_Q] = -minv @ b6
    a[:, _N_Q : 2 * _N_Q, 2 * _N_Q :] = -minv[:, :3] @ c_r
    a[:, 2 * _N_Q :, _N_Q : _N_Q + 3] = b_r
    a[:, 2 * _N_Q :, 2 * _N_Q :] = a_r
    b = np.zeros((n, _N_Q))
    b[_N_Q : 2 * _N_Q] = minv
    return a, b


def _output_matrices(m, a, rows):
    """State-to-output rows C of the output rows (the hull-force term is
    :func:`_feedthrough`, the same for every K and C).

    Row names: ``q0..q2`` (hull displacements), ``u0..u2`` (TMD strokes), ``ud0..ud2``
    (stroke velocities), ``twr`` (inertial part of TwrBsMyt, ``-S x'' + Sx z'' - J th''``).
    ``a`` may be one (n, n) or a stack (P, n, n): C is (rows, n) or (P, rows, n).
    """
    n = a.shape[-1]
    c = np.zeros(a.shape[:-2] + (len(rows), n))
    for r, name in enumerate(rows):
        if name == "twr":
            c[..., r, :] = _tower_coef(m) @ a[..., _N_Q : _N_Q + 3, :]
        elif name.startswith("ud"):
            c[..., r, _N_Q + 3 + int(name[2])] = 1.0
        elif name.startswith("u"):
            c[..., r, 3 + int(name[1])] = 1.0
        else:
            c[..., r, int(name[1])] = 1.0
    return c


def _tower_coef(m):
    """TwrBsMyt inertial part per hull acceleration: ``(-S, Sx, -J)``."""
    s_, sx, j_ = m.tower
    return np.array([-s_, sx, -j_])


def _feedthrough(m, rows):
    """Direct hull-force term D (rows, 3) of the output rows (only ``twr`` has one)."""
    d = np.zeros((len(rows), _N_HULL))
    if "twr" in rows:
        d[rows.index("twr")] = _tower_coef(m) @ m.mass_inv[:3, :_N_HULL]
    return d


def _row_plan(m, names):
    """Linear rows needed for the channels; TMD 3 mirrors TMD 2 (same x, same K and C)."""
    mirror = {0: 0, 1: 1, 2: 1 if abs(m.x_tmd[2] - m.x_tmd[1]) < 1e-9 else 2}
    rows = []

    def need(r):
        if r not in rows:
            rows.append(r)

    for name in names:
        if name in ("PtfmSurge", "PtfmHeave", "PtfmPitch"):
            need(f"q{('PtfmSurge', 'PtfmHeave', 'PtfmPitch').index(name)}")
        elif name == "TwrBsMyt":
            need("twr")
            need("q2")
        elif name.startswith("SStC"):
            i = mirror[int(name[4]) - 1]
            kind = name.split("_")[1]
            if kind in ("ZQ", "Fzi"):
                need(f"u{i}")
            if kind in ("ZQD", "Fzi"):
                need(f"ud{i}")
    return rows, mirror


@dataclass
class _Modal:
    lam: np.ndarray  # continuous eigenvalues kept (Im >= 0), (modes,)
    vinv_b: np.ndarray  # (modes, n_in)
    omega_max: float  # largest |Im lam| of all modes [rad s-1]
    v_kept: np.ndarray  # (n, modes): kept right eigenvectors, times 2 for complex pairs
    vinv_kept: np.ndarray  # (modes, n): kept rows of V^-1


def _groups(sizes):
    """Indices grouped by equal size: [(size, indices), ...]."""
    sizes = np.asarray(sizes)
    return [(int(v), np.flatnonzero(sizes == v)) for v in np.unique(sizes)]


def _modal_batch(a, b):
    """Eigen-decompositions of a stack of state matrices a (P, n, n) -> P :class:`_Modal`.

    One batched LAPACK call for all of them, one batched inverse, and the kept-mode
    bookkeeping vectorised over the systems with the same number of kept modes.
    """
    lam, v = np.linalg.eig(a)
    vinv = np.linalg.inv(v)
    keep = lam.imag >= 0
    omega_max = np.max(np.abs(lam.imag), axis=1)
    out = [None] * a.shape[0]
    for n_keep, grp in _groups(keep.sum(axis=1)):
        order = np.argsort(~keep[grp], axis=1, kind="stable")[:, :n_keep]
        lam_k = np.take_along_axis(lam[grp], order, axis=1)
        weight = np.where(lam_k.imag > 0, 2.0, 1.0)
        vinv_k = np.take_along_axis(vinv[grp], order[:, :, None], axis=1)
        v_k = np.take_along_axis(v[grp], order[:, None, :], axis=2) * weight[:, None, :]
        vinv_b = vinv_k @ b
        for g, p in enumerate(grp):
            out[p] = _Modal(
                lam=lam_k[g],
                vinv_b=vinv_b[g],
                omega_max=float(omega_max[p]),
                v_kept=v_k[g],
                vinv_kept=vinv_k[g],
            )
    return out


def _modal(a, b):
    """Eigen-decomposition of one state matrix (n, n) as a :class:`_Modal`."""
    return _modal_batch(a[None], b)[0]


#: Largest growth ``|mu|^-B = exp(|Re lam| dt B)`` of the scaled forcing inside one block
#: of the prefix sum in :func:`_propagate` (e^300 ~ 1e130: far from overflow, and
#: ``|mu|^B`` far from underflow). The sum's rounding error stays relative to its latest
#: terms, so the block length costs no accuracy; the bound only keeps numbers finite.
_SCAN_GROWTH = 300.0
#: Longest block of :func:`_propagate` [steps] (its powers of mu are stored per system).
_SCAN_BLOCK = 128
#: Steps per chunk of :func:`_propagate` (its work buffer, 2 x modes floats per step,
#: then stays in the L2 cache).
_SCAN_CHUNK = 2048


def _powers(mu, n):
    """``mu^(j+1)`` for j < n, (n,) + mu.shape, by repeated doubling (relative error
    ~ log2(n) eps; a complex exp per entry costs several times more)."""
    out = np.empty((n,) + mu.shape, complex)
    out[0] = mu
    done = 1
    while done < n:
        step = min(done, n - done)
        np.multiply(out[:step], out[done - 1], out=out[done : done + step])
        done += step
    return out


@dataclass
class _Propagator:
    """Exact first-order-hold stepping of one constant system in modal form.

    Per mode ``z_{k+1} = mu z_k + r_k``, ``r_k = (g0 - g1) w_k + g1 w_{k+1}``, with
    ``w = V^-1 B u``, ``mu = exp(lam dt)``, ``g0 = (mu - 1)/lam`` and
    ``g1 = (mu - 1 - lam dt)/(lam^2 dt)``. Outputs ``y = Re(C V z)``.
    """

    modal: _Modal
    coef: np.ndarray  # (2 n_in, 2 modes): [u_k, u_k+1] -> interleaved (Re, Im) of r_k
    out: np.ndarray  # (2 modes, n_y): interleaved z -> y
    grow: np.ndarray  # (B, modes): mu^(j+1)
    inv_grow: np.ndarray
    block: int
    chunk: int


def _propagators(modals, c_out, dt, n_in=_N_HULL):
    """One :class:`_Propagator` per modal system, for inputs ``u`` (the first ``n_in``
    generalised forces) and output rows ``c_out`` (P, n_y, n) of the physical state
    (None: the modal states themselves). Vectorised over systems of equal size."""
    out = [None] * len(modals)
    for n_modes, grp in _groups([md.lam.size for md in modals]):
        lam = np.stack([modals[p].lam for p in grp])
        vb = np.stack([modals[p].vinv_b[:, :n_in] for p in grp])
        ldt = lam * dt
        mu = np.exp(ldt)
        g0 = (mu - 1.0) / lam
        g1 = (mu - 1.0 - ldt) / (lam**2 * dt)
        coef = np.concatenate(
            [
                np.swapaxes((g0 - g1)[:, :, None] * vb, 1, 2),
                np.swapaxes(g1[:, :, None] * vb, 1, 2),
            ],
            axis=1,
        )  # (g, 2 n_in, modes)
        coef_r = np.empty(coef.shape[:2] + (2 * n_modes,))
        coef_r[..., 0::2] = coef.real
        coef_r[..., 1::2] = coef.imag
        if c_out is None:
            res = np.broadcast_to(np.eye(2 * n_modes), (grp.size,) + (2 * n_modes,) * 2)
        else:  # Re(cm z) = Re(cm) Re(z) - Im(cm) Im(z)
            cm = c_out[grp] @ np.stack([modals[p].v_kept for p in grp])
            res = np.empty((grp.size, 2 * n_modes, cm.shape[1]))
            res[:, 0::2] = np.swapaxes(cm.real, 1, 2)
            res[:, 1::2] = -np.swapaxes(cm.imag, 1, 2)
        # one block length for the group: the fastest-decaying mode sets it
        decay = float(np.max(-ldt.real)) if n_modes else 0.0
        block = (
            _SCAN_BLOCK if decay <= 0 else int(min(_SCAN_BLOCK, _SCAN_GROWTH / decay))
        )
        block = max(1, block)
        grow = _powers(mu, block)  # (B, g, modes)
        inv_grow = 1.0 / grow
        for g, p in enumerate(grp):
            out[p] = _Propagator(
                modal=modals[p],
                coef=coef_r[g],
                out=res[g],
                grow=grow[:, g],
                inv_grow=inv_grow[:, g],
                block=block,
                chunk=block * max(1, _SCAN_CHUNK // block),
            )
    return out


def _propagate(pr, u, z0, n_out, y):
    """Step ``pr`` over the samples of ``u`` (N, n_in) from modal state ``z0``.

    Writes the outputs of samples 0..n_out-1 (n_out <= N) into ``y`` (rows of a C-ordered
    array) and returns the modal state at sample N - 1. Chunk by chunk: the forcing is
    one real matrix product, then a blocked prefix sum (inside a block of B steps
    ``z_{s+b+1} = mu^(b+1) (z_s + sum_{j<=b} mu^-(j+1) r_{s+j})``, with B short enough that
    ``|mu|^-B`` stays finite, see ``_SCAN_GROWTH``; only positive powers of ``mu`` reach
    the result), a short loop carries the block-start states ``z_s``, and one product
    gives the outputs.
    """
    n = u.shape[0]
    n_modes = pr.modal.lam.size
    b = pr.block
    buf = np.empty((1 + pr.chunk, 2 * n_modes))
    zc = buf.view(complex)
    starts = np.empty((-(-pr.chunk // b), n_modes), complex)
    mu_b = pr.grow[-1]
    z = np.array(z0, complex)
    s = 0
    while s < n - 1:
        steps = min(pr.chunk, n - 1 - s)
        nbk = -(-steps // b)
        zc[0] = z
        np.matmul(
            np.concatenate([u[s : s + steps], u[s + 1 : s + steps + 1]], axis=1),
            pr.coef,
            out=buf[1 : steps + 1],
        )
        buf[steps + 1 : nbk * b + 1] = 0.0
        blocks = zc[1 : nbk * b + 1].reshape(nbk, b, n_modes)
        blocks *= pr.inv_grow
        np.cumsum(blocks, axis=1, out=blocks)
        starts[0] = z
        for i in range(nbk - 1):
            starts[i + 1] = mu_b * (starts[i] + blocks[i, -1])
        blocks += starts[:nbk, None, :]
        blocks *= pr.grow
        hi = min(s + steps, n_out)
        if hi > s:
            np.matmul(buf[: hi - s], pr.out, out=y[s:hi])
        z = zc[steps].copy()
        s += steps
    if n_out == n:
        y[n - 1] = z.view(float) @ pr.out
    return z


def _foh_filter(modal, u, dt, z0):
    """Modal states (modes, N), complex, of the exact first-order-hold recursion over the
    samples of ``u`` from ``z0`` (see :class:`_Propagator`)."""
    pr = _propagators([modal], None, dt, n_in=u.shape[1])[0]
    y = np.empty((u.shape[0], 2 * modal.lam.size))
    _propagate(pr, u, z0, u.shape[0], y)
    return y.view(complex).T


def _physical(modal, z):
    """Physical state (n,) of modal coordinates z of the kept modes."""
    return (modal.v_kept @ z).real


# --------------------------------------------------------------------------------------
# schedule checks
# --------------------------------------------------------------------------------------
def _check_schedule(schedule, case_id="?", m_tmd=None):
    k = np.asarray(schedule["stiffness"].values, float)
    c = np.asarray(schedule["damping"].values, float)
    if k.ndim != 2 or k.shape[1] != _N_TMD:
        raise ValueError(
            f"case {case_id}: schedule stiffness must have shape (n, 3), got {k.shape}"
        )
    if not np.all(np.isfinite(k)) or np.any(k <= 0):
        raise ValueError(
            f"case {case_id}: TMD stiffness must be positive and finite [N m-1], got "
            f"min {np.nanmin(k)!r}"
        )
    if not np.all(np.isfinite(c)) or np.any(c < 0):
        raise ValueError(
            f"case {case_id}: TMD damping must be non-negative and finite [N s m-1], got "
            f"min {np.nanmin(c)!r}"
        )
    if m_tmd is not None:  # eq. 9: C = 2 zeta sqrt(K m) with zeta in [0, 1]
        zeta = c / (2.0 * np.sqrt(k * np.asarray(m_tmd, float)))
        if np.any(zeta > 1.0 + 1e-9):
            i, j = np.unravel_index(int(np.argmax(zeta)), zeta.shape)
            raise ValueError(
                f"case {case_id}: TMD {j + 1} damping ratio zeta = C/(2 sqrt(K m)) = "
                f"{zeta[i, j]:.6g} (K = {k[i, j]:.6g} N m-1, C = {c[i, j]:.6g} N s m-1, "
                f"m = {np.asarray(m_tmd, float)[j]:.6g} kg) is outside [0, 1]; allowed: "
                "underdamped TMDs, C <= 2 sqrt(K m) (eq. 9)"
            )
    bad = ~(
        np.isclose(k[:, 1], k[:, 2], rtol=1e-9)
        & np.isclose(c[:, 1], c[:, 2], rtol=1e-9)
    )
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ValueError(
            f"case {case_id}: TMDs 2 and 3 must share K and C (the surrogate has no roll DOF; "
            f"columns at y = +-44.8 m would make a roll moment), but at t = "
            f"{float(schedule['time'][i])} s K = {k[i, 1]:.6g} / {k[i, 2]:.6g} N m-1, "
            f"C = {c[i, 1]:.6g} / {c[i, 2]:.6g} N s m-1"
        )
    return k, c


def _check_dt(omega_max, dt, case_id="?"):
    if omega_max * dt >= np.pi:
        raise ValueError(
            f"case {case_id}: dt = {dt} s aliases the fastest mode ({omega_max:.4g} rad/s, "
            f"period {2 * np.pi / omega_max:.4g} s); use dt < {np.pi / omega_max:.4g} s or a "
            "softer TMD"
        )


# --------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------
def _resolve_options(fidelity, second_order):
    return True if second_order is None else bool(second_order)


def _channels(channels):
    if channels is None:
        return list(CHANNELS)
    unknown = [c for c in channels if c not in CHANNELS]
    if unknown:
        raise KeyError(f"unknown channel(s) {unknown}; known: {list(CHANNELS)}")
    return list(channels)


def _assemble(m, rows, y, names, mirror, k_t, c_t, eta_t):
    """Channels from the linear rows: equilibrium, units, TwrBsMyt gravity part, Fzi.

    y : (..., n_rows) row outputs; k_t, c_t : (..., 3) K and C at each sample.
    """
    s_, sx, _j = m.tower
    q0 = m.equilibrium
    data = {}
    for name in names:
        if name == "Wave1Elev":
            data[name] = eta_t
        elif name in ("PtfmSurge", "PtfmHeave"):
            d = 0 if name == "PtfmSurge" else 1
            data[name] = y[..., rows.index(f"q{d}")] + q0[d]
        elif name == "PtfmPitch":
            data[name] = np.rad2deg(y[..., rows.index("q2")] + q0[2])
        elif name == "TwrBsMyt":
            th = y[..., rows.index("q2")] + q0[2]
            lin = y[..., rows.index("twr")]
            data[name] = (
                lin + m.g * (sx * np.cos(th) + s_ * np.sin(th))
            ) / 1000.0  # kN m
        else:
            n = int(name[4]) - 1
            i = mirror[n]
            kind = name.split("_")[1]
            if kind == "ZQ":
                data[name] = y[..., rows.index(f"u{i}")]
            elif kind == "ZQD":
                data[name] = y[..., rows.index(f"ud{i}")]
            else:
                data[name] = (
                    k_t[..., n] * y[..., rows.index(f"u{i}")]
                    + c_t[..., n] * y[..., rows.index(f"ud{i}")]
                )
    return data


_BUILD_KEYS = (
    "radiation_dt",
    "radiation_tmax",
    "heave_states",
    "surge_pitch_states",
    "mooring_dynamics",
    "mooring_cycles",
)


def _check_build(m, build):
    """Build settings passed with the simulation options must match the model file's."""
    for key, value in build.items():
        if value is None:
            continue
        stored = m.ds.attrs.get(f"build_{key}")
        same = (
            stored == value
            if isinstance(value, str) or isinstance(stored, str)
            else stored is not None and np.isclose(float(stored), float(value))
        )
        if not same:
            raise ValueError(
                f"the surrogate model was built with {key} = {stored!r}, but the options "
                f"ask for {value!r}; rebuild results/model/surrogate.nc"
            )


def simulate(
    case,
    *,
    model,
    second_order=None,
    initial_state="rest",
    channels=None,
    radiation_dt=None,
    radiation_tmax=None,
    heave_states=None,
    surge_pitch_states=None,
    mooring_dynamics=None,
    mooring_amplitudes=None,
    mooring_cycles=None,
    drag_window=600.0,
):
    """Simulate one case with the surrogate (DESIGN §3).

    Parameters
    ----------
    case : fowtwin.engines.Case
        Elevation, TMD schedule (piecewise constant K, C; switch times rounded to the nearest
        step), fidelity and dt. The case dt must divide the record length into whole steps.
    model : path, xarray.Dataset or SurrogateModel
        ``results/model/surrogate.nc`` (see :func:`load_model`).
    second_order : bool, optional
        Include the difference-frequency force; default True (both fidelities).
    initial_state : {"rest", "periodic"}
        Start at rest in the static equilibrium (as OpenFAST), or in the periodic steady state
        of the record (constant schedules only; equals :func:`simulate_constant` with
        ``initial_state="periodic"``).
    channels : sequence of str, optional
        Output channels (default all :data:`fowtwin.engines.CHANNELS`).
    drag_window : float or None
        Re-linearise the quadratic drag per window of this length [s] (from the response's
        velocity std in each window), so a record whose sea state changes (the study's
        tests) gets the damping of each block; only from rest and for records longer than
        1.5 windows. None: one linearisation for the whole record.
    radiation_dt, radiation_tmax, heave_states, surge_pitch_states, mooring_dynamics, \
mooring_amplitudes, mooring_cycles : optional
        The ``engine.surrogate`` build settings; when given they must equal those the model
        was built with (a stale model file is an error; amplitudes are not checked).

    Returns
    -------
    xarray.Dataset
        Channels on ``time`` [s]; attrs ``engine``, ``engine_version`` (fowtwin version +
        model hash), ``fidelity``, ``fidelity_note``, ``case_id``, ``wave_forces``,
        ``drag_linearisation``, ``drag_damping_diagonal``, ``initial_state``.

    Raises
    ------
    ValueError
        If the schedule breaks the shared K/C of TMDs 2 and 3, has K <= 0 or C < 0, the dt
        aliases the fastest mode, ``initial_state`` is invalid, or the build settings differ.
    """
    return simulate_batch(
        [case],
        model=model,
        second_order=second_order,
        initial_state=initial_state,
        channels=channels,
        radiation_dt=radiation_dt,
        radiation_tmax=radiation_tmax,
        heave_states=heave_states,
        surge_pitch_states=surge_pitch_states,
        mooring_dynamics=mooring_dynamics,
        mooring_amplitudes=mooring_amplitudes,
        mooring_cycles=mooring_cycles,
        drag_window=drag_window,
    )[0]


def simulate_batch(
    cases,
    *,
    model,
    second_order=None,
    initial_state="rest",
    channels=None,
    radiation_dt=None,
    radiation_tmax=None,
    heave_states=None,
    surge_pitch_states=None,
    mooring_dynamics=None,
    mooring_amplitudes=None,
    mooring_cycles=None,
    drag_window=600.0,
):
    """Simulate many cases (same options as :func:`simulate`); one Dataset per case.

    Wave forces are computed once per distinct elevation record and reused, and system
    decompositions once per distinct (K, C) set.
    """
    m = load_model(model)
    _check_build(
        m,
        {
            "radiation_dt": radiation_dt,
            "radiation_tmax": radiation_tmax,
            "heave_states": heave_states,
            "surge_pitch_states": surge_pitch_states,
            "mooring_dynamics": mooring_dynamics,
            "mooring_cycles": mooring_cycles,
        },
    )
    if initial_state not in ("rest", "periodic"):
        raise ValueError(
            f"initial_state must be 'rest' or 'periodic', got {initial_state!r}"
        )
    names = _channels(channels)
    out = []
    modal_cache = {}
    for case in cases:
        if not isinstance(case, Case):
            raise TypeError(
                f"expected a fowtwin.engines.Case, got {type(case).__name__}"
            )
        out.append(
            _simulate_one(
                m, case, names, second_order, initial_state, modal_cache, drag_window
            )
        )
    return out


def _prepare(m, k_s, c_s, b_eq, used, rows, dt, cache, cid):
    """Cache keys of the systems (K, C, B_eq) and propagators for the used ones missing
    from ``cache``, decomposed together (one batched eigen-solve)."""
    b_all = np.broadcast_to(b_eq, (len(k_s), 3, 3))
    keys = [
        (tuple(kk), tuple(cc), bb.tobytes(), tuple(rows), dt)
        for kk, cc, bb in zip(k_s, c_s, b_all, strict=True)
    ]
    new = {}
    for i, key in enumerate(keys):
        if used[i] and key not in cache and key not in new:
            new[key] = i
    if new:
        idx = np.fromiter(new.values(), int)
        a, b = _state_space_batch(m, k_s[idx], c_s[idx], b_all[idx])
        modals = _modal_batch(a, b)
        for md in modals:
            _check_dt(md.omega_max, dt, cid)
        c_out = _output_matrices(m, a, rows)
        cache.update(zip(new, _propagators(modals, c_out, dt), strict=True))
    return keys


def _run_intervals(
    m, f_full, n_steps, dt, starts, lengths, k_s, c_s, b_eq, rows, initial, cache, cid
):
    """Row outputs (n_steps, n_rows) of the piecewise-constant system (exact FOH).

    ``b_eq`` is one linearised drag matrix (3, 3) or one per interval (n, 3, 3). The
    systems not yet in ``cache`` are decomposed together (one batched eigen-solve).
    """
    u = f_full[:n_steps]
    y = np.empty((n_steps, len(rows)))
    keys = _prepare(m, k_s, c_s, b_eq, np.asarray(lengths) > 0, rows, dt, cache, cid)
    state = np.zeros(2 * _N_Q + m.radiation[0].shape[0])
    # periodic start (one interval): one period of the forcing, wrapping to its first row
    wrapped = np.vstack([f_full, f_full[:1]]) if initial == "periodic" else None
    for i0, length, key in zip(starts, lengths, keys, strict=True):
        if length == 0:
            continue
        pr = cache[key]
        if wrapped is not None:
            zp = _propagate(pr, wrapped, np.zeros(pr.modal.lam.size, complex), 0, y)
            z0 = zp / (1.0 - np.exp(pr.modal.lam * dt * f_full.shape[0]))
        else:
            z0 = pr.modal.vinv_kept @ state
        # include the next interval's first sample: the FOH ramp of the last step needs it
        i1 = min(i0 + length + 1, n_steps)
        z = _propagate(pr, u[i0:i1], z0, length, y[i0 : i0 + length])
        state = _physical(pr.modal, z)
    y += u @ _feedthrough(m, rows).T
    return y


def _record(elevation, dt, duration=None):
    t_e = elevation["time"].values
    eta = np.asarray(elevation.values, float)
    dt_e = float(t_e[1] - t_e[0])
    tmax = float(t_e[-1] if duration is None else duration)
    n_steps = int(np.floor(tmax / dt + 1e-9)) + 1
    return t_e, eta, dt_e, n_steps


def _drag(m, eta, dt_e, dt, so, k, c, locked=False):
    spec = _spectrum_cached(m, eta, dt_e, dt, so)
    w = 2 * np.pi * np.fft.rfftfreq(eta.size, dt_e)
    power = np.abs(spec) ** 2
    keep = (power > 1e-14 * power.max(axis=0)).any(axis=1)
    band = np.flatnonzero(keep & (w <= m.excitation[0][-1] + 1e-9))
    b_eq, _sig = _linearise_drag(m, w[band], spec[band], eta.size, k, c, locked=locked)
    return b_eq, w[band], spec[band], band


def _simulate_one(
    m, case, names, second_order, initial_state, modal_cache, drag_window=None
):
    cid = case.case_id
    so = _resolve_options(case.fidelity, second_order)
    k_s, c_s = _check_schedule(case.schedule, cid, m.m_tmd)
    dt = float(case.dt)
    t_e, eta, dt_e, n_steps = _record(case.elevation, dt, case.tmax)
    f = _forces_on_grid(m, eta, dt_e, dt, so)
    time = np.arange(n_steps) * dt
    st = case.schedule["time"].values
    starts = np.clip(np.rint(st / dt).astype(int), 0, n_steps)
    lengths = np.diff(np.append(starts, n_steps))
    if initial_state == "periodic" and np.count_nonzero(lengths) > 1:
        raise ValueError(
            f"case {cid}: initial_state='periodic' needs a constant schedule; this one has "
            f"{np.count_nonzero(lengths)} intervals"
        )
    # drag linearisation at the time-weighted mean setting, from the record's forces
    wts = lengths / max(lengths.sum(), 1)
    k_mean = (wts[:, None] * k_s).sum(0, keepdims=True)
    c_mean = (wts[:, None] * c_s).sum(0, keepdims=True)
    b_eq, wb, sb, band = _drag(m, eta, dt_e, dt, so, k_mean, c_mean)
    b_eq = b_eq[0]
    b_int = b_eq
    note = "stochastic, per case, at the time-weighted mean TMD setting"
    if (
        drag_window is not None
        and initial_state == "rest"
        and n_steps * dt > 1.5 * drag_window
    ):
        starts, lengths, k_s, c_s, b_int = _windowed_drag(
            m,
            wb,
            sb,
            band,
            eta.size,
            n_steps,
            dt,
            dt_e,
            starts,
            lengths,
            k_s,
            c_s,
            k_mean,
            c_mean,
            b_eq,
            drag_window,
        )
        note = (
            f"stochastic, per {drag_window:g} s window (sigma_v of the response at the "
            "mean TMD setting in each window; one correction pass)"
        )
    rows, mirror = _row_plan(m, names)
    y = _run_intervals(
        m,
        f,
        n_steps,
        dt,
        starts,
        lengths,
        k_s,
        c_s,
        b_int,
        rows,
        initial_state,
        modal_cache,
        cid,
    )
    k_t = np.repeat(k_s, lengths, axis=0)
    c_t = np.repeat(c_s, lengths, axis=0)
    eta_t = np.interp(time, t_e, eta) if "Wave1Elev" in names else None
    data = _assemble(m, rows, y, names, mirror, k_t, c_t, eta_t)
    ds = xr.Dataset({n: ("time", data[n]) for n in names}, coords={"time": time})
    ds.attrs.update(_attrs(m, case.fidelity, cid, so, initial_state))
    ds.attrs["drag_linearisation"] = note
    ds.attrs["drag_damping_diagonal"] = np.diagonal(b_eq).tolist()
    return ds


def _windowed_drag(
    m,
    wb,
    sb,
    band,
    n,
    n_steps,
    dt,
    dt_e,
    starts,
    lengths,
    k_s,
    c_s,
    k_mean,
    c_mean,
    b_eq,
    window,
):
    """Split the schedule at drag windows and give each piece its window's B_eq.

    sigma_v per window is the standard deviation, within the window, of the hull velocity
    response at the mean TMD setting and the record-wide B_eq (a first-order correction
    for records whose sea state changes).
    """
    q, _u = _solve_fd(m, wb, sb, k_mean, c_mean, b_eq[None])
    n_f = _fine_n(n, dt_e, dt)
    full = np.zeros((3, n_f // 2 + 1), complex)
    full[:, band] = 1j * wb[None, :] * q[0].T
    vel = np.fft.irfft(full, n=n_f, axis=1)[:, :n_steps] * (n_f / n)
    w_len = max(1, int(round(window / dt)))
    w_starts = np.arange(0, n_steps, w_len)
    coef = np.sqrt(8.0 / np.pi)
    b_win = np.stack(
        [coef * m.bquad * vel[:, i : i + w_len].std(axis=1)[None, :] for i in w_starts]
    )
    cuts = np.union1d(starts[lengths > 0], w_starts)
    new_len = np.diff(np.append(cuts, n_steps))
    sched_idx = np.searchsorted(starts, cuts, side="right") - 1
    win_idx = np.searchsorted(w_starts, cuts, side="right") - 1
    return cuts, new_len, k_s[sched_idx], c_s[sched_idx], b_win[win_idx]


def _attrs(m, fidelity, case_id, second_order, initial):
    return {
        "engine": ENGINE,
        "engine_version": m.version,
        "fidelity": fidelity,
        "fidelity_note": FIDELITY_NOTES[fidelity],
        "case_id": case_id,
        "wave_forces": "first + second order (difference QTF)"
        if second_order
        else "first order",
        "drag_linearisation": "stochastic, per case, at the time-weighted mean TMD setting",
        "initial_state": initial,
        "model_hash": m.hash,
    }


_CHUNK = 16


def _fd_rows(out, rows, q, u, wb, band, tower, n_f, n, n_steps):
    """Time series of the output rows from frequency-domain responses into out (rows, P, t)."""
    s_, sx, j_ = tower
    full = np.zeros((q.shape[0], n_f // 2 + 1), complex)
    for r, name in enumerate(rows):
        if name == "twr":
            x = (wb**2)[None, :] * (s_ * q[..., 0] - sx * q[..., 1] + j_ * q[..., 2])
        elif name.startswith("ud"):
            x = 1j * wb[None, :] * u[..., int(name[2])]
        elif name.startswith("u"):
            x = u[..., int(name[1])]
        else:
            x = q[..., int(name[1])]
        full[:, band] = x
        out[r] = np.fft.irfft(full, n=n_f, axis=1)[:, :n_steps] * (n_f / n)


def simulate_constant(
    elevation,
    stiffness,
    damping,
    *,
    model,
    dt=0.05,
    duration=None,
    fidelity="full",
    second_order=None,
    channels=None,
    initial_state="rest",
    locked=False,
):
    """Many constant K/C parameter sets on one wave record at once (the GA batch path).

    Exactly the linear model of :func:`simulate` (same forces, radiation fit, and drag
    linearisation per set, over the whole record). ``initial_state="rest"`` runs the exact
    time-domain recursion per set (equal to :func:`simulate` of each set with
    ``drag_window=None``); ``"periodic"`` solves the periodic
    steady state in the frequency domain for all sets together (fastest; equal to
    ``simulate(..., initial_state="periodic")``): right for long records, wrong for short
    windows that start from rest.

    Parameters
    ----------
    elevation : xarray.DataArray
        ``Wave1Elev`` on a uniform ``time`` from 0. [m]
    stiffness, damping : array-like, shape (P, 3)
        K [N m-1] and C [N s m-1] of TMDs 1..3 for each of P parameter sets.
    model : path, xarray.Dataset or SurrogateModel
    dt : float
        Output step [s]; must divide the record length into whole steps.
    duration : float, optional
        Output length [s]; default the record's.
    fidelity : {"full", "simplified"}
    second_order : bool, optional
        Default as in :func:`simulate`.
    channels : sequence of str, optional
        Output channels (fewer is faster).
    initial_state : {"rest", "periodic"}
        See above.
    locked : bool
        TMDs locked to the hull (their mass rides along; strokes and forces are 0): the
        model that equals the base deck (``initial_state="periodic"`` only).

    Returns
    -------
    xarray.Dataset
        Channels on (``case``, ``time``); ``stiffness``, ``damping`` on (``case``, ``tmd``);
        ``drag_damping`` on (``case``, ``dof``); attrs as :func:`simulate`.

    Raises
    ------
    ValueError
        As :func:`simulate`, or if the shapes are not (P, 3).
    """
    m = load_model(model)
    names = _channels(channels)
    so = _resolve_options(fidelity, second_order)
    if initial_state not in ("rest", "periodic"):
        raise ValueError(
            f"initial_state must be 'rest' or 'periodic', got {initial_state!r}"
        )
    if locked and initial_state != "periodic":
        raise ValueError(
            "locked TMDs are solved in the frequency domain only: "
            "use initial_state='periodic'"
        )
    k = np.atleast_2d(np.asarray(stiffness, float))
    c = np.atleast_2d(np.asarray(damping, float))
    if k.shape != c.shape or k.shape[1] != _N_TMD:
        raise ValueError(
            f"stiffness and damping must both be (P, 3), got {k.shape}, {c.shape}"
        )
    sched = xr.Dataset(
        {
            "stiffness": (("case", "tmd"), k),
            "damping": (("case", "tmd"), c),
            "time": ("case", np.zeros(k.shape[0])),
        }
    )
    _check_schedule(sched, "batch", None if locked else m.m_tmd)
    dt = float(dt)
    t_e, eta, dt_e, n_steps = _record(elevation, dt, duration)
    n = eta.size
    n_f = _fine_n(n, dt_e, dt)
    if not locked:
        _check_dt(float(np.sqrt(k / m.m_tmd).max()), dt, "batch")
    # parameter sets in chunks: per-set results do not depend on the chunking, and small
    # chunks keep the (sets x frequencies x 3 x 3) temporaries in cache
    chunks = [slice(i, i + _CHUNK) for i in range(0, k.shape[0], _CHUNK)]
    parts = [_drag(m, eta, dt_e, dt, so, k[sl], c[sl], locked) for sl in chunks]
    b_eq = np.concatenate([pt[0] for pt in parts])
    _b, wb, sb, band = parts[0]
    p = k.shape[0]
    rows, mirror = _row_plan(m, names)
    time = np.arange(n_steps) * dt
    if initial_state == "rest":
        f = _forces_on_grid(m, eta, dt_e, dt, so)
        y = np.empty((p, n_steps, len(rows)))
        cache = {}
        _prepare(m, k, c, b_eq, np.ones(p, bool), rows, dt, cache, "batch")
        for i in range(p):
            y[i] = _run_intervals(
                m,
                f,
                n_steps,
                dt,
                [0],
                [n_steps],
                k[i : i + 1],
                c[i : i + 1],
                b_eq[i],
                rows,
                "rest",
                cache,
                "batch",
            )
    else:
        s_, sx, j_ = m.tower
        y = np.empty((len(rows), p, n_steps))
        for sl in chunks:
            q, u = _solve_fd(m, wb, sb, k[sl], c[sl], b_eq[sl], locked)
            _fd_rows(y[:, sl], rows, q, u, wb, band, (s_, sx, j_), n_f, n, n_steps)
        y = np.moveaxis(y, 0, -1)
    eta_t = np.broadcast_to(np.interp(time, t_e, eta), (p, n_steps))
    data = _assemble(m, rows, y, names, mirror, k[:, None, :], c[:, None, :], eta_t)
    data = {name: (("case", "time"), v) for name, v in data.items()}
    ds = xr.Dataset(
        data,
        coords={
            "case": np.arange(p),
            "time": np.arange(n_steps) * dt,
            "tmd": np.array(TMDS),
        },
    )
    ds["stiffness"] = (("case", "tmd"), k)
    ds["damping"] = (("case", "tmd"), c)
    ds["drag_damping"] = (
        ("case", "dof"),
        np.diagonal(b_eq, axis1=1, axis2=2),
        {"units": "SI", "long_name": "linearised AddBQuad damping (diagonal)"},
    )
    ds.attrs.update(_attrs(m, fidelity, "batch", so, initial_state))
    ds.attrs["tmd_locked"] = int(bool(locked))
    ds.attrs["method"] = (
        "time domain, exact FOH per set"
        if initial_state == "rest"
        else "frequency domain (periodic steady state), exact per parameter set"
    )
    return ds
