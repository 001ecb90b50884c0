"""The built-in surrogate engine: a linear time-domain model of the same platform (DESIGN §3).

State ``s = [q, qdot, xi]`` with generalised coordinates ``q = [x, z, theta, u1, u2, u3]``
(surge, heave, pitch of the hull about its static equilibrium and the TMD strokes relative to
the hull) and the radiation-memory states ``xi`` (Cummins' equation [1]_ with its memory
fitted by ERA [2]_)::

    (M_rb + A_inf) q'' + (B_lin + B_drag + B_tmd(t)) q' + (K_hull + K_tmd(t)) q
        = F1(t) + F2(t) - C_r xi ,      xi' = A_r xi + B_r q'_hull

The TMD spring and damper only add diagonal terms, so the mass matrix is constant. Wave loads
are inputs computed from the elevation record (:mod:`.forces`): first order from WAMIT's
``.3`` by FFT and the second-order difference-frequency force from the full ``.12d`` QTF [3]_.
HydroDyn's quadratic drag ``AddBQuad`` is linearised stochastically per case [4]_
(:func:`.frequency.drag_matrix`).

Time integration (:mod:`.modal`) is the exact first-order-hold discretisation of each
interval of constant K and C, in modal form. With constant K and C per case,
:func:`simulate_constant` solves the same linear model for many parameter sets at once.

Fidelity: the surrogate has one set of equations, and it is the DOF set of the study's
simplified model [5]_ as the project's OpenFAST deck realises it
(``openfast_templates/simplified.yaml``): a rigid platform in surge, heave and pitch, a
rigid tower, no rotor, plus the three vertical TMDs. Both fidelities are accepted and give
these equations; ``fidelity_note`` in every output says so (:data:`FIDELITY_NOTES`). The
study's larger time step and fewer outputs are the caller's ``dt`` and ``channels``.

Public API: :class:`SurrogateEngine` (via ``fowtwin.engines.get_engine("surrogate", ...)``),
:func:`simulate`, :func:`simulate_batch`, :func:`simulate_constant`, :func:`load_model`,
:func:`wave_forces`, :func:`rao`.

References
----------
.. [1] Cummins, W. E. (1962). The impulse response function and ship motions.
   Schiffstechnik 9, 101-109.
.. [2] Juang, J.-N. and Pappa, R. S. (1985). An eigensystem realization algorithm for modal
   parameter identification and model reduction. Journal of Guidance, Control, and
   Dynamics 8(5), 620-627. https://doi.org/10.2514/3.20031
.. [3] WAMIT, Inc. (2020). WAMIT User Manual, version 7.4. https://www.wamit.com/manual.htm
.. [4] Roberts, J. B. and Spanos, P. D. (2003). Random Vibration and Statistical
   Linearization. Dover.
.. [5] The reproduced study: "Digital Twin Model Development for Mitigating Floating
   Offshore Wind Turbine Motions Due to Wave Actions", section "Simplified Time-Domain
   OpenFAST model".
"""

from __future__ import annotations

import numpy as np
import scipy.fft
import xarray as xr

from fowtwin.engines import TMDS, Case, check_settings
from fowtwin.engines.surrogate.cases import (
    ENGINE,
    FIDELITY_NOTES,
    Record,
    _attrs,
    _check_fidelity,
    _check_gain_sets,
    _check_initial,
    _simulate_one,
    prepare_second_order,
    with_tmd_second_order,
)
from fowtwin.engines.surrogate.channels import (
    assemble,
    channel_names,
    fd_rows,
    row_plan,
)
from fowtwin.engines.surrogate.forces import (
    _forces_on_grid,
    tmd_second_order_terms,
    wave_forces,
)
from fowtwin.engines.surrogate.frequency import (
    _adjugate3,
    _hull_impedance,
    _solve3,
    band_drag,
    rao,
    record_band,
)
from fowtwin.engines.surrogate.modal import (
    Intervals,
    Systems,
    _check_dt,
    _prepare,
    run_intervals,
)
from fowtwin.engines.surrogate.model import N_TMD, SurrogateModel, load_model

__all__ = [
    "FIDELITY_NOTES",
    "SurrogateEngine",
    "SurrogateModel",
    "load_model",
    "rao",
    "simulate",
    "simulate_batch",
    "simulate_constant",
    "wave_forces",
]

#: Parameter sets per chunk of :func:`simulate_constant` (small chunks keep the
#: sets x frequencies x 3 x 3 temporaries in cache; results do not depend on it).
_CHUNK = 16


# --------------------------------------------------------------------------------------
# public API
# --------------------------------------------------------------------------------------
def simulate(
    case,
    *,
    model,
    second_order=None,
    initial_state="rest",
    channels=None,
    drag_window=600.0,
    stroke_limit=None,
):
    """Simulate one case with the surrogate (DESIGN §3).

    Parameters
    ----------
    case : fowtwin.engines.Case
        Elevation, TMD schedule (piecewise constant K, C; switch times rounded to the nearest
        step), fidelity (both give the same model, see the module docstring) and dt. The
        case dt must divide the record length into whole steps.
    model : path, xarray.Dataset or SurrogateModel
        ``results/model/surrogate.nc`` (see :func:`load_model`).
    second_order : bool, optional
        Include the second-order loads: the difference-frequency wave force (full QTF) and
        the TMD masses' own second-order loads
        (:func:`~fowtwin.engines.surrogate.forces.tmd_second_order`); default True (both
        fidelities). False gives the exactly linear model.
    initial_state : {"rest", "deck", "periodic"}
        Start at rest in the static equilibrium, at rest in the deck's initial pose (where
        OpenFAST starts), or in the periodic steady state
        of the record (constant schedules only; equals :func:`simulate_constant` with
        ``initial_state="periodic"``).
    channels : sequence of str, optional
        Output channels (default all :data:`fowtwin.engines.CHANNELS`).
    drag_window : float or None
        Re-linearise the quadratic drag per window of this length [s] (from the response's
        velocity std in each window), so a record whose sea state changes (the study's
        tests) gets the damping of each block; only from rest and for records longer than
        1.5 windows. None: one linearisation for the whole record.
    stroke_limit : float, optional
        Stroke limit [m] (``tmd.stroke_limit_m``): the surrogate has no end stops, so every
        excursion of a stroke past it is counted and warned about
        (:func:`~fowtwin.engines.surrogate.cases.flag_strokes`); None = not checked.

    Returns
    -------
    xarray.Dataset
        Channels on ``time`` [s]; attrs ``engine``, ``engine_version`` (fowtwin version +
        model hash), ``fidelity``, ``fidelity_note``, ``case_id``, ``wave_forces``,
        ``drag_linearisation``, ``drag_damping_diagonal``, ``initial_state``,
        ``tmd_locked`` and, with a stroke limit, ``stroke_limit_m``,
        ``stroke_excursions`` and ``stroke_max_m`` (per TMD). A locked schedule
        (:func:`fowtwin.engines.locked_schedule`) gives zero strokes and TMD forces.

    Raises
    ------
    ValueError
        If the schedule breaks the shared K/C of TMDs 2 and 3, has K <= 0 or C < 0, the dt
        aliases the fastest mode, or ``initial_state`` or the fidelity is invalid. Any
        damping ratio ζ = C/(2√(K m)) >= 0 is accepted (over-damped TMDs are well posed;
        the study's ζ <= 1 is the lookup GA's bound, ``lookup.zeta_bounds``).
    """
    return simulate_batch(
        [case],
        model=model,
        second_order=second_order,
        initial_state=initial_state,
        channels=channels,
        drag_window=drag_window,
        stroke_limit=stroke_limit,
    )[0]


def simulate_batch(
    cases,
    *,
    model,
    second_order=None,
    initial_state="rest",
    channels=None,
    drag_window=600.0,
    stroke_limit=None,
):
    """Simulate many cases (options as :func:`simulate`); one Dataset per case.

    Wave forces are computed once per distinct elevation record and reused, and system
    decompositions once per distinct (K, C) set.
    """
    m = load_model(model)
    _check_initial(initial_state)
    names = channel_names(channels)
    so = True if second_order is None else bool(second_order)
    cache = {}
    out = []
    for case in cases:
        if not isinstance(case, Case):
            raise TypeError(
                f"expected a fowtwin.engines.Case, got {type(case).__name__}"
            )
        out.append(
            _simulate_one(
                m, case, names, (so, initial_state, drag_window, stroke_limit), cache
            )
        )
    return out


def _constant_rest(m, rec, so, k, c, b_eq, rows):
    """Rows (P, t, rows) of constant sets from rest: the exact recursion per set."""
    f = _forces_on_grid(m, rec.eta, rec.dt_e, rec.dt, so)
    p = k.shape[0]
    y = np.empty((p, rec.n_steps, len(rows)))
    sy = Systems(rows, rec.dt, "batch")
    sets = Intervals(np.zeros(p, int), np.ones(p, int), k, c, b_eq)
    _prepare(m, sets, np.ones(p, bool), sy)
    if so:
        prepare_second_order(m, sets, rec, "batch", sy.cache, "rest")
    for i in range(p):
        one = Intervals([0], [rec.n_steps], k[i : i + 1], c[i : i + 1], b_eq[i])
        f_i = (
            with_tmd_second_order(m, f, one, rec, "batch", sy.cache, "rest")
            if so
            else f
        )
        y[i] = run_intervals(m, f_i, one, sy, "rest")
    return y


def _constant_periodic(m, rec, band, k, c, b_eq, rows, locked, so=True):
    """Rows (P, t, rows) of constant sets in the periodic steady state, solved in the
    frequency domain for a chunk of sets at a time."""
    p = k.shape[0]
    y = np.empty((len(rows), p, rec.n_steps))
    for i in range(0, p, _CHUNK):
        sl = slice(i, i + _CHUNK)
        z, r = _hull_impedance(m, band.w, k[sl], c[sl], b_eq[sl], locked)
        adj = _adjugate3(z)  # shared by the first- and second-order solves

        def solve(spec, z=z, r=r, adj=adj):
            q = _solve3(z, np.broadcast_to(spec, z.shape[:2] + (3,)), adj)
            return q, r * (q[..., 1, None] - q[..., 2, None] * m.x_tmd)

        q, u = solve(band.spec)
        if so and not locked:  # the same impedances for the second-order loads
            q2, u2 = solve(_second_order_spectrum(m, rec, band, q, u))
            q, u = q + q2, u + u2
        fd_rows(m, y[:, sl], rows, q, u, band, rec)
    return np.moveaxis(y, 0, -1)


def _second_order_spectrum(m, rec, band, q, u):
    """The band spectrum (P, nb, 3) of the TMDs' second-order hull loads
    (:func:`~fowtwin.engines.surrogate.forces.tmd_second_order_terms`) of the periodic
    response q, u (P, nb, 3) (one period of the record on the output grid)."""

    # the signals are band-limited (bins <= top): sample one period just finely enough that
    # no product (bins <= 2 top) aliases onto a band bin, n_c > 3 top, not on the output
    # grid; an FFT-friendly length
    top = int(band.index.max())
    n_c = min(rec.n_f, scipy.fft.next_fast_len(3 * top + 1, real=True))
    w2 = band.w**2
    # the factors of the products, derivatives exactly in the frequency domain (the coarse
    # grid is no place for finite differences): theta, x'', theta'', strokes
    cols = np.zeros((q.shape[0], 3 + u.shape[2], n_c // 2 + 1), complex)
    at = (slice(None), slice(None), band.index)
    cols[at] = np.concatenate(
        [
            q[:, None, :, 2],
            -w2 * q[:, None, :, 0],
            -w2 * q[:, None, :, 2],
            np.swapaxes(u, 1, 2),
        ],
        axis=1,
    )
    x = np.fft.irfft(cols, n=n_c, axis=-1) * (n_c / rec.n)
    x[:, 0] += m.equilibrium[2]  # the total pitch
    s, q_pitch = tmd_second_order_terms(
        m, x[:, 0], x[:, 1], x[:, 2], np.swapaxes(x[:, 3:], 1, 2)
    )
    spec = np.fft.rfft(np.stack([s, q_pitch], axis=1), axis=-1)[at] * (rec.n / n_c)
    out = np.zeros(q.shape, complex)
    out[..., 0] = w2 * spec[:, 0]  # Q_surge = -s''
    out[..., 2] = spec[:, 1]
    return out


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
    ``drag_window=None``); ``"periodic"`` solves the periodic steady state in the frequency
    domain for all sets together (fastest; equal to ``simulate(...,
    initial_state="periodic")``): right for long records, wrong for short windows that start
    from rest.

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
        Recorded in the attrs; both give the same model (module docstring).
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
    names = channel_names(channels)
    _check_fidelity(fidelity)
    so = True if second_order is None else bool(second_order)
    _check_initial(initial_state)
    if locked and initial_state != "periodic":
        raise ValueError(
            "locked TMDs are solved in the frequency domain only: "
            "use initial_state='periodic'"
        )
    k = np.atleast_2d(np.asarray(stiffness, float))
    c = np.atleast_2d(np.asarray(damping, float))
    if k.shape != c.shape or k.shape[1] != N_TMD:
        raise ValueError(
            f"stiffness and damping must both be (P, 3), got {k.shape}, {c.shape}"
        )
    _check_gain_sets(k, c, "batch")
    rec = Record.of(elevation, float(dt), duration)
    _ = rec.n_f  # raises unless dt divides the record into whole steps
    if not locked:
        _check_dt(float(np.sqrt(k / m.m_tmd).max()), rec.dt, "batch")
    band = record_band(m, rec, so)
    b_eq = np.concatenate(
        [
            band_drag(m, rec, band, k[i : i + _CHUNK], c[i : i + _CHUNK], locked)
            for i in range(0, k.shape[0], _CHUNK)
        ]
    )
    rows = row_plan(m, names)
    if initial_state == "rest":
        y = _constant_rest(m, rec, so, k, c, b_eq, rows)
    else:
        y = _constant_periodic(m, rec, band, k, c, b_eq, rows, locked, so)
    p = k.shape[0]
    eta_t = np.broadcast_to(np.interp(rec.time, rec.t_e, rec.eta), (p, rec.n_steps))
    data = assemble(m, rows, y, names, k[:, None, :], c[:, None, :], eta_t)
    ds = xr.Dataset(
        {name: (("case", "time"), v) for name, v in data.items()},
        coords={"case": np.arange(p), "time": rec.time, "tmd": np.array(TMDS)},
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


# --------------------------------------------------------------------------------------
# the engine object
# --------------------------------------------------------------------------------------
class SurrogateEngine:
    """The surrogate behind the common engine interface (:func:`fowtwin.engines.get_engine`).

    Parameters
    ----------
    model : path, xarray.Dataset or SurrogateModel
        ``results/model/surrogate.nc``.
    tmd_mass : float
        Mass of each hull TMD (``tmd.mass``) [kg]; must equal the mass the model was built
        with.
    second_order, initial_state, drag_window, stroke_limit : optional
        As :func:`simulate`.

    Raises
    ------
    TypeError
        For an unknown or missing setting.
    ValueError
        If ``tmd_mass`` differs from the model file's TMD mass.
    """

    name = ENGINE
    SETTINGS = (
        "model",
        "tmd_mass",
        "second_order",
        "initial_state",
        "drag_window",
        "stroke_limit",
    )

    def __init__(self, **settings):
        check_settings(self.name, settings, self.SETTINGS, ("model", "tmd_mass"))
        self.model = load_model(settings["model"])
        mass = float(settings["tmd_mass"])
        if not np.allclose(self.model.m_tmd, mass, rtol=1e-12, atol=0.0):
            raise ValueError(
                f"surrogate engine: tmd_mass = {mass:g} kg (tmd.mass) differs from the TMD "
                f"mass {self.model.m_tmd.tolist()} kg stored in the model file; rebuild "
                "results/model/surrogate.nc with this tmd.mass"
            )
        self.options = {
            "second_order": settings.get("second_order"),
            "initial_state": settings.get("initial_state", "rest"),
            "drag_window": settings.get("drag_window", 600.0),
            "stroke_limit": settings.get("stroke_limit"),
        }
        _check_initial(self.options["initial_state"])

    @property
    def version(self):
        """fowtwin version + model hash."""
        return self.model.version

    def simulate(self, case):
        """One :class:`~fowtwin.engines.Case` (see :func:`simulate`)."""
        return simulate(case, model=self.model, **self.options)

    def simulate_batch(self, cases):
        """Many cases, one Dataset each (see :func:`simulate_batch`)."""
        return simulate_batch(cases, model=self.model, **self.options)

    def simulate_constant(
        self, elevation, stiffness, damping, *, dt, fidelity, channels=None
    ):
        """P constant K/C sets on one record, from the engine's ``initial_state`` (see
        :func:`simulate_constant`)."""
        return simulate_constant(
            elevation,
            stiffness,
            damping,
            model=self.model,
            dt=dt,
            fidelity=fidelity,
            second_order=self.options["second_order"],
            channels=channels,
            initial_state=self.options["initial_state"],
        )

    @property
    def stroke_limit(self):
        """The stroke limit whose excursions :meth:`simulate` flags [m] (None: unchecked)."""
        return self.options["stroke_limit"]
