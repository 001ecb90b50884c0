"""Mooring of the hull: MoorPy statics, the static equilibrium and MoorDyn line dynamics.

* :func:`mooring_system` loads the deck's MoorDyn file into MoorPy with the ``Vessel``
  points on one body at the PRP; :func:`mooring_stiffness` and :func:`fairlead_tensions`
  linearise it and read the tensions at a hull pose;
* :func:`static_equilibrium` balances weight, buoyancy, hydrostatics and the nonlinear
  mooring (Newton with the linearised restoring);
* :func:`identify_mooring_dynamics` identifies the mooring-line inertia and damping from
  forced harmonic fairlead motion in MoorDyn.

References
----------
.. [1] M. Hall et al., MoorPy, a quasi-static mooring analysis library in Python, NREL,
   https://github.com/NREL/MoorPy.
.. [2] M. Hall and A. Goupee, "Validation of a lumped-mass mooring line model with DeepCwind
   semisubmersible model test data", Ocean Engineering 104, pp. 590-603, 2015,
   doi:10.1016/j.oceaneng.2015.05.035 (MoorDyn).
.. [3] C. Allen et al., "Definition of the UMaine VolturnUS-S Reference Platform Developed for
   the IEA Wind 15-Megawatt Offshore Reference Wind Turbine", NREL/TP-5000-76773, 2020.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fowtwin.errors import DeckError
from fowtwin.model import HULL_INDEX

__all__ = [
    "background_motion",
    "fairlead_jacobian",
    "fairlead_tensions",
    "fairlead_velocity_rms",
    "identify_mooring_dynamics",
    "mooring_state",
    "mooring_stiffness",
    "mooring_system",
    "static_equilibrium",
]


def mooring_system(moordyn_file, depth):
    """A MoorPy system of a MoorDyn file with its ``Vessel`` points on one coupled body.

    Parameters
    ----------
    moordyn_file : path-like
        MoorDyn input file of the deck.
    depth : float
        Water depth [m].

    Returns
    -------
    moorpy.System
        Initialised system; ``system.bodyList[0]`` is the platform at the PRP.
    """
    import contextlib
    import io

    import moorpy

    with contextlib.redirect_stdout(io.StringIO()):
        ms = moorpy.System(file=str(moordyn_file), depth=float(depth))
        body = ms.addBody(-1, np.zeros(6))
        n_vessel = 0
        for p in ms.pointList:
            if p.type == -1:
                rel = np.array(p.r, float)
                p.type = 1
                body.attachPoint(p.number, rel)
                n_vessel += 1
        if n_vessel == 0:
            raise DeckError(
                f"{moordyn_file}: no Vessel points to attach to the platform"
            )
        ms.initialize()
    return ms


def mooring_state(ms, q):
    """Mooring force (surge, heave, pitch) and fairlead tensions at hull pose q."""
    body = ms.bodyList[0]
    body.setPosition([q[0], 0.0, q[1], 0.0, q[2], 0.0])
    ms.solveEquilibrium()
    f = body.getForces(lines_only=True)
    tension = np.array([line.TB for line in ms.lineList])
    return f[list(HULL_INDEX)], tension


def fairlead_tensions(ms, q):
    """Fairlead tensions [N] of every mooring line at hull pose q = (surge, heave, pitch)."""
    return mooring_state(ms, q)[1]


def mooring_stiffness(ms, q):
    """Linearised mooring stiffness (3x3, surge/heave/pitch) from MoorPy at pose q."""
    mooring_state(ms, q)
    k = ms.getCoupledStiffnessA(lines_only=True)
    return k[np.ix_(HULL_INDEX, HULL_INDEX)]


def static_equilibrium(
    ms, *, c_hst, buoyancy, weight, first_moment_x, first_moment_z, g, fixed_surge=None
):
    """Static pose of the hull under weight, buoyancy, hydrostatics and nonlinear mooring.

    Parameters
    ----------
    ms : moorpy.System
        From :func:`mooring_system`.
    c_hst : array (3, 3)
        Linear hydrostatic restoring (surge, heave, pitch). [SI]
    buoyancy, weight : float
        ``rho g V0`` and the total weight ``M g``. [N]
    first_moment_x, first_moment_z : float
        ``sum(m x)`` and ``sum(m z)`` of all masses. [kg m]
    g : float
        Gravity [m s-2].
    fixed_surge : float, optional
        Hold surge at this offset (mooring offset test) and balance heave and pitch. [m]

    Returns
    -------
    numpy.ndarray, shape (3,)
        (surge [m], heave [m], pitch [rad]).
    """

    def residual(q):
        f_moor, _ = mooring_state(ms, q)
        f_hst = -c_hst @ q
        th = q[2]
        grav_m = g * (first_moment_x * np.cos(th) + first_moment_z * np.sin(th))
        return np.array(
            [
                f_moor[0] + f_hst[0],
                buoyancy - weight + f_moor[1] + f_hst[1],
                f_moor[2] + f_hst[2] + grav_m,
            ]
        )

    free = [0, 1, 2] if fixed_surge is None else [1, 2]
    q = np.zeros(3) if fixed_surge is None else np.array([fixed_surge, 0.0, 0.0])
    c_grav = np.diag([0.0, 0.0, -g * first_moment_z])
    for _ in range(50):  # Newton with the linearised restoring as Jacobian
        r = residual(q)
        jac = c_hst + c_grav + mooring_stiffness(ms, q)
        step = np.linalg.solve(jac[np.ix_(free, free)], r[free])
        q[free] += step
        if np.all(np.abs(step) < np.array([1e-9, 1e-9, 1e-11])[free]):
            break
    if np.max((np.abs(residual(q)) / np.array([1e4, 1e5, 1e6]))[free]) > 1.0:
        raise DeckError(f"static equilibrium did not converge (pose {q})")
    return q


def _vessel_points(moordyn_file):
    """Body-fixed positions of the ``Vessel`` points of a MoorDyn file, in file order."""
    pts, in_points = [], False
    for line in (
        Path(moordyn_file).read_text(encoding="utf-8", errors="replace").splitlines()
    ):
        up = line.strip().upper()
        if up.startswith("---"):
            in_points = "POINT" in up or "CONNECTION" in up or "NODE" in up
            continue
        parts = line.split()
        if in_points and len(parts) >= 5 and parts[1].lower() in ("vessel", "coupled"):
            pts.append([float(parts[2]), float(parts[3]), float(parts[4])])
    if not pts:
        raise DeckError(f"{moordyn_file}: no Vessel points")
    return np.array(pts)


def identify_mooring_dynamics(
    moordyn_file,
    *,
    q0,
    k_static,
    periods,
    amplitudes,
    cycles=3,
    dt=0.05,
    background=None,
    dofs=(0, 1, 2),
):
    """Mooring-line inertia and damping from forced harmonic fairlead motion in MoorDyn.

    For each hull DOF j the fairleads follow ``q = q0 + e_j A_j sin(w_j t)`` (one ramped cycle,
    then ``cycles`` analysed cycles) and the hull force of the lines is fitted by
    ``F = F0 + a sin + b cos``. With ``F = -(K q + B q' + M q'')`` per unit motion:
    ``M_ij = (K_ij + a_i / A_j) / w_j^2`` (``K`` = the quasi-static MoorPy stiffness, so M
    also absorbs any MoorDyn-MoorPy stiffness difference) and ``B_ij = -b_i / (w_j A_j)``.

    Parameters
    ----------
    moordyn_file : path-like
        The deck's MoorDyn input (run by the ``moordyn`` package in a temporary folder).
    q0 : array (3,)
        Mean hull pose (surge [m], heave [m], pitch [rad]).
    k_static : array (3, 3)
        Quasi-static mooring stiffness at q0 [SI].
    periods, amplitudes : array (3,)
        Forcing period [s] and amplitude [m, m, rad] per DOF.
    cycles : int
        Analysed cycles per run.
    dt : float
        Coupling step [s] (MoorDyn sub-steps with its own dtM).
    background : (array (k,), array (k, 3) complex), optional
        Wave-frequency hull motion superposed on every run, ``q_b(t) = Re sum_k A_k
        exp(i w_k t)`` (frequencies [rad s-1], complex amplitudes [m, m, rad]): the
        identification then gives the line damping *in waves*, where the line drag sees the
        wave-frequency fairlead motion too (:func:`fowtwin.model.lines.wave_line_damping`).
        The background is uncorrelated with the harmonic forcing, so the fit still isolates
        the response at the forcing frequency.
    dofs : sequence of int
        Hull DOFs forced (0 surge, 1 heave, 2 pitch); the columns of the others are zero.

    Returns
    -------
    dict
        ``added_mass`` and ``damping`` (3, 3, symmetrised over the forced DOFs) [SI],
        ``residual`` (3,) (rms of the fit residual over the force amplitude of the forced
        DOF) [-].
    """
    import shutil
    import tempfile

    import moordyn

    fair = _vessel_points(moordyn_file)
    bg_force = {}

    def q0_t(t):
        return np.tile(np.asarray(q0, float), (t.size, 1))

    def ramped_background(t):
        if background is None:
            zero = np.zeros((t.size, 3))
            return zero, zero
        period = float(max(periods[j] for j in dofs))
        ramp = np.where(t < period, 0.5 * (1 - np.cos(np.pi * t / period)), 1.0)
        dramp = np.where(
            t < period, 0.5 * np.pi / period * np.sin(np.pi * t / period), 0.0
        )
        q_b, v_b = background_motion(*background, t)
        return ramp[:, None] * q_b, ramp[:, None] * v_b + dramp[:, None] * q_b

    def bg_q(t):
        return ramped_background(t)[0]

    def bg_v(t):
        return ramped_background(t)[1]

    added = np.zeros((3, 3))
    damp = np.zeros((3, 3))
    resid = np.zeros(3)
    with tempfile.TemporaryDirectory(prefix="fowtwin-moordyn-") as tmp:
        inp = Path(tmp) / "mooring.dat"
        shutil.copy(moordyn_file, inp)
        for j in dofs:
            w = 2 * np.pi / float(periods[j])
            amp = float(amplitudes[j])
            t, q, v, s, c = _harmonic_motion(q0, j, periods[j], amp, cycles, dt)
            force = _run_moordyn(moordyn, inp, fair, q + bg_q(t), v + bg_v(t), t, dt)
            if background is not None:
                # the background alone on the same grid, subtracted: what remains is the
                # response to the harmonic forcing in the presence of the background
                key = t.size
                if key not in bg_force:
                    bg_force[key] = _run_moordyn(
                        moordyn, inp, fair, q0_t(t) + bg_q(t), bg_v(t), t, dt
                    )
                force = force - bg_force[key]
            sel = t >= periods[j] - 1e-9
            basis = np.stack([np.ones(sel.sum()), s[sel], c[sel]], axis=1)
            coef, *_ = np.linalg.lstsq(basis, force[sel], rcond=None)
            fit = basis @ coef
            a, b = coef[1], coef[2]
            added[:, j] = (k_static[:, j] + a / amp) / w**2
            damp[:, j] = -b / (w * amp)
            scale = np.hypot(a[j], b[j])
            resid[j] = float(np.sqrt(np.mean((force[sel, j] - fit[:, j]) ** 2)) / scale)
    forced = np.zeros((3, 3), bool)
    forced[np.ix_(list(dofs), list(dofs))] = True
    return {
        "added_mass": np.where(forced, 0.5 * (added + added.T), 0.0),
        "damping": np.where(forced, 0.5 * (damp + damp.T), 0.0),
        "residual": resid,
    }


def background_motion(omega, amplitude, t):
    """Hull motion and velocity ``Re sum_k A_k exp(i w_k t)`` on times ``t``.

    Parameters
    ----------
    omega : array (k,)
        Frequencies [rad s-1].
    amplitude : array (k, 3) complex
        Complex amplitudes of surge [m], heave [m], pitch [rad].
    t : array (n,)
        Times [s].

    Returns
    -------
    (q, v) : arrays (n, 3)
        Displacements [m, m, rad] and velocities [m s-1, m s-1, rad s-1].
    """
    phase = np.exp(1j * np.outer(t, omega))  # (n, k)
    q = (phase @ amplitude).real
    v = (phase @ (1j * omega[:, None] * amplitude)).real
    return q, v


def fairlead_jacobian(fairleads):
    """Fairlead displacement per hull DOF, (n_fair, 2, 3): rows horizontal x and vertical z
    of each fairlead, columns surge [m], heave [m], pitch [rad] (small rotations).

    Parameters
    ----------
    fairleads : array (n_fair, 3)
        Body-fixed fairlead positions (x, y, z) [m].
    """
    fair = np.asarray(fairleads, float)
    jac = np.zeros((fair.shape[0], 2, 3))
    jac[:, 0, 0] = 1.0
    jac[:, 0, 2] = fair[:, 2]
    jac[:, 1, 1] = 1.0
    jac[:, 1, 2] = -fair[:, 0]
    return jac


def fairlead_velocity_rms(fairleads, covariance):
    """RMS fairlead velocity ``s``: sqrt of the mean over fairleads of the variance of the
    fairlead velocity (x and z), from the hull velocity covariance.

    ``s^2 = (1/n) sum_i trace(J_i Sigma_v J_i^T)`` with ``J_i`` of :func:`fairlead_jacobian`.
    It is the velocity scale of the line drag's linearisation in waves (see
    :func:`fowtwin.model.lines.wave_line_damping`).

    Parameters
    ----------
    fairleads : array (n_fair, 3)
        Body-fixed fairlead positions [m].
    covariance : array (..., 3, 3)
        Covariance of the hull velocities (surge, heave, pitch) [m2 s-2, m2 s-2 rad-1 ...].

    Returns
    -------
    numpy.ndarray, shape (...)
        s [m s-1].
    """
    jac = fairlead_jacobian(fairleads)
    var = np.einsum("fad,...de,fae->...", jac, np.asarray(covariance), jac)
    return np.sqrt(np.maximum(var, 0.0) / jac.shape[0])


def _harmonic_motion(q0, j, period, amp, cycles, dt):
    """Pose and velocity of a ramped harmonic forcing of DOF ``j`` about ``q0``.

    One cosine-ramped cycle, then ``cycles`` full ones: ``q_j = q0_j + A r(t) sin(w t)``.

    Returns
    -------
    tuple
        ``t`` (n,) [s], ``q`` and ``v`` (n, 3) [m, m, rad / per s], ``sin(w t)`` and
        ``cos(w t)`` (n,).
    """
    w = 2 * np.pi / float(period)
    t = np.arange(0.0, (cycles + 1) * float(period) + dt / 2, dt)
    ramp = np.where(t < period, 0.5 * (1 - np.cos(np.pi * t / period)), 1.0)
    dramp = np.where(
        t < period,
        0.5 * np.pi / period * np.sin(np.pi * t / period),
        0.0,
    )
    s, c = np.sin(w * t), np.cos(w * t)
    q = np.tile(np.asarray(q0, float), (t.size, 1))
    v = np.zeros((t.size, 3))
    q[:, j] += amp * ramp * s
    v[:, j] = amp * (ramp * w * c + dramp * s)
    return t, q, v, s, c


def _run_moordyn(moordyn, inp, fair, q, v, t, dt):
    """Hull force (surge, heave, pitch about the moving PRP) of MoorDyn under rigid motion."""
    import os

    def fairleads(qq, vv):
        x = fair[:, 0] + qq[0] + fair[:, 2] * qq[2]
        z = fair[:, 2] + qq[1] - fair[:, 0] * qq[2]
        vx = np.full(len(fair), vv[0]) + fair[:, 2] * vv[2]
        vz = np.full(len(fair), vv[1]) - fair[:, 0] * vv[2]
        pos = np.stack([x, fair[:, 1], z], axis=1)
        vel = np.stack([vx, np.zeros(len(fair)), vz], axis=1)
        return pos, vel

    out = np.zeros((t.size, 3))
    devnull = os.open(os.devnull, os.O_WRONLY)
    saved = os.dup(1)
    os.dup2(devnull, 1)  # MoorDyn prints every step to stdout
    try:
        system = moordyn.Create(str(inp))
        pos, vel = fairleads(q[0], v[0])
        if moordyn.Init(system, pos.ravel().tolist(), vel.ravel().tolist()) != 0:
            raise DeckError(f"MoorDyn failed to initialise {inp}")
        for k in range(t.size):
            pos, vel = fairleads(q[k], v[k])
            f = np.asarray(
                moordyn.Step(
                    system, pos.ravel().tolist(), vel.ravel().tolist(), t[k], dt
                )
            ).reshape(-1, 3)
            rx = pos[:, 0] - q[k, 0]
            rz = pos[:, 2] - q[k, 1]
            out[k] = [f[:, 0].sum(), f[:, 2].sum(), (rz * f[:, 0] - rx * f[:, 2]).sum()]
        moordyn.Close(system)
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)
    return out
