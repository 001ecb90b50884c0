"""State space of the surrogate and its exact modal first-order-hold discretisation.

State ``s = [q, qdot, xi]`` (generalised coordinates, velocities, radiation-memory states of
the ERA fit of the Cummins retardation). Each interval of constant K and C is stepped
exactly for forces that are linear between samples (first-order hold), mode by mode: an
independent one-pole recursion per kept eigenvalue, evaluated block-wise by prefix sums
(:func:`_propagate`).

References
----------
.. [1] Cummins, W. E. (1962). The impulse response function and ship motions.
   Schiffstechnik 9, 101-109.
.. [2] Franklin, G. F., Powell, J. D. and Workman, M. L. (1998). Digital Control of Dynamic
   Systems, 3rd ed., section 6.3 (triangle-hold equivalent). Addison-Wesley.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from fowtwin.engines.surrogate.channels import feedthrough, output_matrices
from fowtwin.engines.surrogate.model import N_HULL, N_Q

__all__ = ["Intervals", "Systems", "fastest_mode", "run_intervals"]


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
    n = 2 * N_Q + nr
    p = stiffness.shape[0]
    tmd = np.arange(3, N_Q)
    k6 = np.zeros((p, N_Q, N_Q))
    b6 = np.zeros((p, N_Q, N_Q))
    k6[:, :3, :3] = m.stiffness_hull
    b6[:, :3, :3] = m.damping_hull + b_drag
    k6[:, tmd, tmd] = stiffness
    b6[:, tmd, tmd] = damping
    minv = m.mass_inv
    a = np.zeros((p, n, n))
    a[:, :N_Q, N_Q : 2 * N_Q] = np.eye(N_Q)
    a[:, N_Q : 2 * N_Q, :N_Q] = -minv @ k6
    a[:, N_Q : 2 * N_Q, N_Q : 2 * N_Q] = -minv @ b6
    a[:, N_Q : 2 * N_Q, 2 * N_Q :] = -minv[:, :3] @ c_r
    a[:, 2 * N_Q :, N_Q : N_Q + 3] = b_r
    a[:, 2 * N_Q :, 2 * N_Q :] = a_r
    b = np.zeros((n, N_Q))
    b[N_Q : 2 * N_Q] = minv
    return a, b


@dataclass
class _Modal:
    """Kept modes (one of each complex pair) of a continuous state matrix."""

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


def _propagators(modals, c_out, dt, n_in=N_HULL):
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


def _check_dt(omega_max, dt, case_id="?"):
    """Raise a ValueError if ``dt`` [s] aliases a mode of ``omega_max`` [rad s-1]."""
    if omega_max * dt >= np.pi:
        raise ValueError(
            f"case {case_id}: dt = {dt} s aliases the fastest mode ({omega_max:.4g} rad/s, "
            f"period {2 * np.pi / omega_max:.4g} s); use dt < {np.pi / omega_max:.4g} s or a "
            "softer TMD"
        )


@dataclass(frozen=True)
class Intervals:
    """A piecewise-constant system on the output grid: interval i holds from sample
    ``starts[i]`` for ``lengths[i]`` samples with TMD ``stiffness[i]`` [N m-1],
    ``damping[i]`` [N s m-1] and linearised drag ``drag`` (one (3, 3) or (n, 3, 3))."""

    starts: np.ndarray
    lengths: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    drag: np.ndarray

    @property
    def n_steps(self):
        """Output samples covered (the last interval ends the record)."""
        return int(self.starts[-1] + self.lengths[-1])


@dataclass
class Systems:
    """Propagators of the systems met so far, for the output ``rows`` at step ``dt`` [s]
    (``case_id`` is named in errors)."""

    rows: list
    dt: float
    case_id: str
    cache: dict = field(default_factory=dict)


def _system_keys(iv):
    """Cache keys (K, C, B_eq) of the systems of ``iv``, and B_eq per interval."""
    b_all = np.broadcast_to(iv.drag, (len(iv.stiffness), 3, 3))
    keys = [
        (tuple(kk), tuple(cc), bb.tobytes())
        for kk, cc, bb in zip(iv.stiffness, iv.damping, b_all, strict=True)
    ]
    return keys, b_all


def _modals(m, iv, idx, cache, state=None):
    """The :class:`_Modal` of the intervals ``idx`` of ``iv``, cached in ``cache`` (for any
    output rows and step); the missing ones are decomposed together (one batched
    eigen-solve) from their state matrices ``state`` = (A (len(idx), n, n), B), built here
    for the missing ones only if not given."""
    keys, b_all = _system_keys(iv)
    modal_keys = [("modal", keys[i]) for i in idx]
    missing = [j for j, key in enumerate(modal_keys) if key not in cache]
    if missing:
        if state is None:
            sel = np.asarray(idx)[missing]
            a, b = _state_space_batch(m, iv.stiffness[sel], iv.damping[sel], b_all[sel])
        else:
            a, b = state[0][missing], state[1]
        for j, md in zip(missing, _modal_batch(a, b), strict=True):
            cache[modal_keys[j]] = md
    return [cache[key] for key in modal_keys]


def fastest_mode(m, iv, cache):
    """Largest modal frequency [rad s-1] of the systems of ``iv`` (decomposed into
    ``cache``)."""
    idx = np.flatnonzero(np.asarray(iv.lengths) > 0)
    return max(md.omega_max for md in _modals(m, iv, idx, cache))


def _prepare(m, iv, used, sy):
    """Cache keys of the systems (K, C, B_eq) of ``iv`` and propagators for the used ones
    missing from ``sy.cache`` (their eigen-decompositions shared through the cache with
    Systems of other output rows and steps)."""
    systems, b_all = _system_keys(iv)
    keys = [(*key, tuple(sy.rows), sy.dt) for key in systems]
    new = {}
    for i, key in enumerate(keys):
        if used[i] and key not in sy.cache and key not in new:
            new[key] = i
    if new:
        idx = np.fromiter(new.values(), int)
        a, b = _state_space_batch(m, iv.stiffness[idx], iv.damping[idx], b_all[idx])
        modals = _modals(m, iv, idx, sy.cache, (a, b))
        for md in modals:
            _check_dt(md.omega_max, sy.dt, sy.case_id)
        c_out = output_matrices(m, a, sy.rows)
        sy.cache.update(zip(new, _propagators(modals, c_out, sy.dt), strict=True))
    return keys


def run_intervals(m, f_full, iv, sy, initial):
    """Row outputs (n_steps, n_rows) of the piecewise-constant system (exact FOH).

    ``f_full`` are the hull forces on the output grid (at least ``iv.n_steps`` samples;
    ``initial="periodic"`` takes them as one period and starts in the periodic state of
    the single interval; ``"deck"`` starts at rest in the deck's initial platform pose,
    ``"rest"`` at rest in the static equilibrium). The systems not yet in ``sy`` are
    decomposed together.
    """
    dt = sy.dt
    n_steps = iv.n_steps
    u = f_full[:n_steps]
    y = np.empty((n_steps, len(sy.rows)))
    keys = _prepare(m, iv, np.asarray(iv.lengths) > 0, sy)
    state = np.zeros(2 * N_Q + m.radiation[0].shape[0])
    if initial == "deck":  # at rest in the deck's initial pose (OpenFAST's start)
        state[:N_HULL] = m.deck_initial_offset
    # periodic start (one interval): one period of the forcing, wrapping to its first row
    wrapped = np.vstack([f_full, f_full[:1]]) if initial == "periodic" else None
    for i0, length, key in zip(iv.starts, iv.lengths, keys, strict=True):
        if length == 0:
            continue
        pr = sy.cache[key]
        if wrapped is not None:
            zp = _propagate(pr, wrapped, np.zeros(pr.modal.lam.size, complex), 0, y)
            z0 = zp / (1.0 - np.exp(pr.modal.lam * dt * f_full.shape[0]))
        else:
            z0 = pr.modal.vinv_kept @ state
        # include the next interval's first sample: the FOH ramp of the last step needs it
        i1 = min(i0 + length + 1, n_steps)
        z = _propagate(pr, u[i0:i1], z0, length, y[i0 : i0 + length])
        state = _physical(pr.modal, z)
    y += u @ feedthrough(m, sy.rows).T
    return y
