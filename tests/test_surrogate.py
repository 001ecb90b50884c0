"""Tests of the surrogate engine (fowtwin.engines.surrogate)."""

import numpy as np
import pytest
import scipy.integrate
import xarray as xr
from _records import burst_elevation
from _surrogate_model import built_model

from fowtwin import tmd
from fowtwin.engines import CHANNELS, Case, constant_schedule, make_schedule
from fowtwin.engines import surrogate as sg
from fowtwin.engines.surrogate import modal as sg_modal

M_TMD = 686000.0


@pytest.fixture(scope="module")
def model():
    return sg.load_model(built_model())


@pytest.fixture(scope="module")
def linear_model():
    """The model without its amplitude-dependent damping (AddBQuad drag, in-wave line
    damping): exactly linear, for transfer-function checks."""
    ds = built_model().copy(deep=True)
    ds["quadratic_damping"][:] = 0.0
    ds["mooring_wave_damping"][:] = 0.0
    ds.attrs["model_hash"] = ds.attrs["model_hash"] + "-nodrag"
    return sg.load_model(ds)


def random_record(duration, dt, hs=6.3, tp=11.46, seed=3):
    """A periodic random-phase JONSWAP-like record on the FFT grid of its own length."""
    rng = np.random.default_rng(seed)
    n = int(round(duration / dt))
    f = np.fft.rfftfreq(n, dt)
    fp = 1 / tp
    s = np.zeros_like(f)
    band = (f > 0.04) & (f < 0.3)
    s[band] = f[band] ** -5 * np.exp(-1.25 * (fp / f[band]) ** 4)
    s *= (hs / 4) ** 2 / (s.sum() * (f[1] - f[0]))
    amp = np.sqrt(2 * s * (f[1] - f[0]))
    y = amp * np.exp(1j * rng.uniform(0, 2 * np.pi, f.size)) * n / 2
    eta = np.fft.irfft(y, n)
    return xr.DataArray(
        eta, dims="time", coords={"time": np.arange(n) * dt}, name="Wave1Elev"
    )


def sinusoid(omega, amplitude, n_periods, steps_per_period):
    period = 2 * np.pi / omega
    dt = period / steps_per_period
    t = np.arange(n_periods * steps_per_period) * dt
    return xr.DataArray(
        amplitude * np.cos(omega * t), dims="time", coords={"time": t}
    ), dt


def tuned(period, zeta):
    k = tmd.stiffness_from_period(period, M_TMD)
    return np.full(3, k), np.full(3, tmd.damping_from_ratio(zeta, k, M_TMD))


def fit_harmonic(t, y, omega):
    basis = np.stack([np.cos(omega * t), -np.sin(omega * t), np.ones_like(t)], axis=1)
    coef = np.linalg.lstsq(basis, y, rcond=None)[0]
    return coef[0] + 1j * coef[1]


@pytest.mark.parametrize("period", [7.0, 11.46, 20.0, 28.0])
def test_rao_equals_time_domain_single_sinusoid(linear_model, period):
    """Frequency-domain RAO of the same coefficients = TD steady response within 1 %."""
    omega = 2 * np.pi / period
    eta, dt = sinusoid(omega, 1.0, 12, 200)
    k, c = tuned(25.0, 0.1)
    case = Case(elevation=eta, schedule=constant_schedule(k, c), dt=dt)
    res = sg.simulate(
        case, model=linear_model, second_order=False, initial_state="periodic"
    )
    hull, stroke = sg.rao([omega], k, c, model=linear_model)
    t = res.time.values
    q0 = linear_model.equilibrium
    got = {
        "surge": fit_harmonic(t, res.PtfmSurge.values - q0[0], omega),
        "heave": fit_harmonic(t, res.PtfmHeave.values - q0[1], omega),
        "pitch": fit_harmonic(t, np.deg2rad(res.PtfmPitch.values) - q0[2], omega),
        "stroke": fit_harmonic(t, res.SStC1_ZQ.values, omega),
    }
    want = {
        "surge": hull[0, 0],
        "heave": hull[0, 1],
        "pitch": hull[0, 2],
        "stroke": stroke[0, 0],
    }
    for name in got:
        assert abs(got[name] - want[name]) <= 0.01 * abs(want[name]), name


@pytest.mark.parametrize("feed_step", [0.05, None], ids=["fine-feed", "default-feed"])
def test_time_domain_equals_frequency_domain_batch(model, monkeypatch, feed_step):
    """The exact modal recursion against the frequency-domain solution (exact derivatives
    of the TMDs' second-order loads), to 0.2 % of the std, with the loads' first-order feed
    on the output grid and with the default coarser feed
    (:data:`~fowtwin.engines.surrogate.cases.SECOND_ORDER_STEP`)."""
    tol = 2e-3
    from fowtwin.engines.surrogate import cases

    if feed_step is not None:
        monkeypatch.setattr(cases, "SECOND_ORDER_STEP", feed_step)
    eta = random_record(1200.0, 0.1)
    k, c = tuned(28.5, 0.15)
    case = Case(elevation=eta, schedule=constant_schedule(k, c), dt=0.05)
    td = sg.simulate(case, model=model, initial_state="periodic")
    fd = sg.simulate_constant(
        eta, [k, k * 1.5], [c, c], model=model, dt=0.05, initial_state="periodic"
    )
    rest = sg.simulate_constant(eta, [k, k * 1.5], [c, c], model=model, dt=0.05)
    one = sg.simulate(case, model=model, drag_window=None)
    np.testing.assert_allclose(rest.PtfmPitch.isel(case=0), one.PtfmPitch, rtol=1e-10)
    for name in (
        "PtfmSurge",
        "PtfmHeave",
        "PtfmPitch",
        "TwrBsMyt",
        "SStC2_ZQ",
        "SStC1_Fzi",
    ):
        a = td[name].values
        b = fd[name].isel(case=0).values
        assert np.max(np.abs(a - b)) < tol * np.std(b), name
        assert abs(np.std(a) / np.std(b) - 1) < 1e-4, name
    assert not np.allclose(fd.PtfmPitch[0], fd.PtfmPitch[1])


def test_piecewise_schedule_matches_independent_integrator(linear_model):
    """Exact FOH per interval vs DOP853 on the same equations with the same switches."""
    eta = random_record(300.0, 0.1, seed=5)
    k1, c1 = tuned(20.0, 0.05)
    k2, c2 = tuned(10.0, 0.3)
    sched = make_schedule([0.0, 100.0, 200.0], [k1, k2, k1 * 2], [c1, c2, c1])
    case = Case(elevation=eta, schedule=sched, dt=0.1)
    res = sg.simulate(case, model=linear_model, second_order=False)
    f = sg.wave_forces(eta, model=linear_model, dt=0.1, second_order=False)
    tf, ff = f.time.values, f.values
    zero = np.zeros((3, 3))
    systems = [
        sg_modal._state_space(linear_model, k, c, zero)
        for k, c in ((k1, c1), (k2, c2), (k1 * 2, c1))
    ]
    state = np.zeros(systems[0][0].shape[0])
    pitch = []
    for i, (a, b) in enumerate(systems):
        t0, t1 = 100.0 * i, min(100.0 * (i + 1), tf[-1])

        def rhs(t, s, a=a, b=b):
            force = np.array([np.interp(t, tf, ff[:, d]) for d in range(3)])
            return a @ s + b[:, :3] @ force

        te = tf[(tf >= t0 - 1e-9) & (tf <= t1 + 1e-9)]
        sol = scipy.integrate.solve_ivp(
            rhs,
            (t0, t1),
            state,
            method="DOP853",
            t_eval=te,
            rtol=1e-9,
            atol=1e-12,
            max_step=0.1,
        )
        state = sol.y[:, -1]
        pitch.append(sol.y[2, :-1] if i < 2 else sol.y[2])
    ref = np.rad2deg(np.concatenate(pitch) + linear_model.equilibrium[2])
    got = res.PtfmPitch.values[: ref.size]
    assert np.max(np.abs(got - ref)) < 1e-4 * np.std(ref)


def test_identical_intervals_equal_one_interval(model):
    eta = random_record(400.0, 0.1, seed=2)
    k, c = tuned(15.0, 0.2)
    one = sg.simulate(
        Case(elevation=eta, schedule=constant_schedule(k, c), dt=0.1), model=model
    )
    split = sg.simulate(
        Case(elevation=eta, schedule=make_schedule([0, 123.4, 250], k, c), dt=0.1),
        model=model,
    )
    for name in CHANNELS:
        np.testing.assert_allclose(split[name], one[name], rtol=1e-9, atol=1e-9)


def test_stiff_tmd_behaves_as_locked_mass(model):
    eta = random_record(1200.0, 0.05, seed=7)
    k = np.full(3, M_TMD * 50.0**2)  # 50 rad/s, far above every hull mode
    c = np.full(3, tmd.damping_from_ratio(0.05, k[0], M_TMD))
    case = Case(elevation=eta, schedule=constant_schedule(k, c), dt=0.05)
    td = sg.simulate(case, model=model, initial_state="periodic")
    locked = sg.simulate_constant(
        eta, [k], [c], model=model, dt=0.05, locked=True, initial_state="periodic"
    )
    for name in ("PtfmSurge", "PtfmHeave", "PtfmPitch", "TwrBsMyt"):
        a, b = td[name].values, locked[name].isel(case=0).values
        assert np.std(a) == pytest.approx(np.std(b), rel=5e-3), name
    assert np.std(td.SStC1_ZQ) < 1e-3 * np.std(td.PtfmHeave)


def test_state_space_poles_match_added_mass_periods(model):
    """Poles of the ERA state space (stiff TMDs) vs det(K - w^2 (M + A(w))) = 0."""
    ds = built_model()
    k = np.full(3, M_TMD * 60.0**2)
    a, _b = sg_modal._state_space(model, k, np.zeros(3), np.zeros((3, 3)))
    lam, vec = np.linalg.eig(a)
    for d, dof in ((1, "heave"), (2, "pitch")):
        mode = np.argmax(np.abs(vec[d]) * (lam.imag > 0.1))
        period = 2 * np.pi / lam[mode].imag
        ref = float(ds.natural_period_locked.sel(dof=dof))
        assert period == pytest.approx(ref, rel=0.01), dof


def test_first_order_force_of_a_sinusoid(model):
    omega = 0.5  # a WAMIT frequency
    eta, dt = sinusoid(omega, 2.0, 8, 100)
    f = sg.wave_forces(eta, model=model, second_order=False)
    w_x, x = model.excitation
    xk = x[np.argmin(np.abs(w_x - omega))]
    t = f.time.values
    for d in range(3):
        ref = 2.0 * np.abs(xk[d]) * np.cos(omega * t + np.angle(xk[d]))
        np.testing.assert_allclose(f.values[:, d], ref, atol=1e-5 * np.abs(ref).max())


def test_second_order_force_of_a_bichromatic_wave(model):
    """Difference-frequency force of two components on QTF grid frequencies (0.6, 0.5)."""
    dt, n = 2 * np.pi / 0.05 / 400, 400  # record length 2 pi / 0.05 s
    t = np.arange(n) * dt
    a1, a2, w1, w2 = 1.5, 2.0, 0.6, 0.5
    eta = xr.DataArray(
        a1 * np.cos(w1 * t) + a2 * np.cos(w2 * t), dims="time", coords={"time": t}
    )
    f2 = (
        sg.wave_forces(eta, model=model).values
        - sg.wave_forces(eta, model=model, second_order=False).values
    )
    w_q, q = model.qtf
    i1, i2 = np.argmin(np.abs(w_q - w1)), np.argmin(np.abs(w_q - w2))
    for d in range(3):
        ref = (
            a1**2 * q[i1, i1, d].real
            + a2**2 * q[i2, i2, d].real
            + 2 * (a1 * a2 * q[i1, i2, d] * np.exp(1j * (w1 - w2) * t)).real
        )
        # QTF grid periods are printed to 5 digits: the grid is 2e-5 rad/s off 0.6 / 0.5
        np.testing.assert_allclose(f2[:, d], ref, atol=5e-4 * np.abs(ref).max())


def _tmd_loads_by_hand(m, t, amp, w):
    """The TMDs' second-order loads of u_i = U_i cos(w_u t), theta = theta_0 +
    P cos(w_p t), x = X cos(w_x t), term by term with exact derivatives (the expanded
    Lagrangian form, independent of the product form the engine evaluates)."""
    (u_a, p_a, x_a), (w_u, w_p, w_x) = amp, w
    c, s_ = np.cos, np.sin
    u = u_a[None] * c(w_u * t)[:, None]
    u_d = -w_u * u_a[None] * s_(w_u * t)[:, None]
    u_dd = -(w_u**2) * u
    th = m.equilibrium[2] + p_a * c(w_p * t)
    th_d, th_dd = -w_p * p_a * s_(w_p * t), -(w_p**2) * p_a * c(w_p * t)
    x_dd = -(w_x**2) * x_a * c(w_x * t)
    q_surge = -(u_dd * th[:, None] + 2 * u_d * th_d[:, None] + u * th_dd[:, None])
    acc = m.g * th[:, None] - x_dd[:, None] - m.z_tmd * th_dd[:, None]
    x_d = -w_x * x_a * s_(w_x * t)
    zeros = np.zeros_like(t)
    rates = (
        np.stack([x_d, zeros, th_d], axis=1),
        np.stack([x_dd, zeros, th_dd], axis=1),
        u_d,
        u_dd,
    )
    return q_surge @ m.m_tmd, (u * acc) @ m.m_tmd, (u, th, x_dd, th_dd), rates


def test_tmd_second_order_loads_time_and_frequency_domain(model):
    """Both evaluations of the TMDs' second-order loads (time domain from exact rates,
    frequency domain on a coarse grid by exact derivatives) against the
    expanded Lagrangian terms of three sinusoids: the products' sum and difference
    frequencies land on the right bins with the right amplitudes."""
    from fowtwin.engines.surrogate import _second_order_spectrum
    from fowtwin.engines.surrogate.cases import Record
    from fowtwin.engines.surrogate.forces import tmd_second_order
    from fowtwin.engines.surrogate.frequency import Band

    n, dt = 4096, 0.5
    t = np.arange(n) * dt
    # stroke, pitch, surge on the record's FFT grid; the band ends at bin 62, so the sum
    # frequencies (89, 118) must be dropped, not aliased onto it
    bins = np.array([60, 29, 58])
    w = 2 * np.pi * bins / (n * dt)
    amp = (np.array([1.5, -0.8, -0.8]), 0.02, 0.7)
    q_surge, q_pitch, (u, th, _x_dd, _th_dd), _ = _tmd_loads_by_hand(model, t, amp, w)
    q = np.stack(
        [amp[2] * np.cos(w[2] * t), np.zeros(n), th - model.equilibrium[2]], axis=1
    )
    top = 62
    idx = np.arange(top + 1)
    band = Band(w=2 * np.pi * idx / (n * dt), spec=np.zeros((idx.size, 3)), index=idx)
    rec = Record(t_e=t, eta=np.zeros(n), dt_e=dt, dt=dt, n_steps=n)
    spec = _second_order_spectrum(
        model,
        rec,
        band,
        np.fft.rfft(q, axis=0)[idx][None],
        np.fft.rfft(u, axis=0)[idx][None],
    )[0]
    for d, ref in ((0, q_surge), (2, q_pitch)):
        ref_spec = np.fft.rfft(ref)[idx]
        scale = np.abs(ref_spec).max()
        np.testing.assert_allclose(spec[:, d], ref_spec, atol=1e-9 * scale)
    np.testing.assert_array_equal(spec[:, 1], 0.0)
    # the difference-frequency pitch moment (bins 60 - 29 = 31) is really there
    assert np.abs(spec[31, 2]) > 0.1 * np.abs(spec[:, 2]).max()
    # time domain, from the exact rates (the feed pass's velocity and acceleration rows)
    qs_f, qp_f, (u_f, th_f, _, _), rates = _tmd_loads_by_hand(model, t, amp, w)
    q_f = np.stack(
        [amp[2] * np.cos(w[2] * t), np.zeros(n), th_f - model.equilibrium[2]], axis=1
    )
    exact = tmd_second_order(model, q_f, u_f, rates=rates)
    np.testing.assert_allclose(exact[:, 0], qs_f, atol=1e-10 * np.abs(qs_f).max())
    np.testing.assert_allclose(exact[:, 2], qp_f, atol=1e-10 * np.abs(qp_f).max())


def test_second_order_force_between_qtf_nodes_is_the_bilinear_qtf_sum(model):
    """Difference-frequency force of a multi-component wave off the QTF nodes.

    Reference: the direct double sum over the components with the QTF interpolated by
    scipy's RegularGridInterpolator (bilinear), ``F2 = sum_ij a_i a_j Re(T(w_i, w_j)
    e^{i (w_i - w_j) t}) / 2 ...`` written as the mean drift plus twice each pair.
    """
    import scipy.interpolate

    n, dt = 4000, 0.25  # record 1000 s: bins of 2 pi / 1000 rad/s
    dw = 2 * np.pi / (n * dt)
    t = np.arange(n) * dt
    bins = np.array([97, 110, 124, 131, 150])  # 0.61 .. 0.94 rad/s, between QTF nodes
    amp = np.array([0.8, 1.3, 1.0, 0.6, 0.9])
    phase = np.array([0.3, 2.0, -1.1, 0.7, 2.9])
    w = bins * dw
    eta = xr.DataArray(
        (amp[:, None] * np.cos(w[:, None] * t + phase[:, None])).sum(0),
        dims="time",
        coords={"time": t},
    )
    f2 = (
        sg.wave_forces(eta, model=model).values
        - sg.wave_forces(eta, model=model, second_order=False).values
    )
    w_q, q = model.qtf
    lo, hi = model.diff_cutoff
    c = amp * np.exp(1j * phase)
    for d in range(3):
        interp = [
            scipy.interpolate.RegularGridInterpolator((w_q, w_q), part)
            for part in (q[..., d].real, q[..., d].imag)
        ]
        ref = np.zeros(n)
        for i in range(w.size):
            for j in range(w.size):
                mu = w[i] - w[j]
                if mu < 0 or (0 < mu < lo) or mu > hi:
                    continue
                tq = interp[0]([w[i], w[j]])[0] + 1j * interp[1]([w[i], w[j]])[0]
                term = c[i] * np.conj(c[j]) * tq * np.exp(1j * mu * t)
                ref += term.real if i == j else 2 * term.real
        np.testing.assert_allclose(f2[:, d], ref, atol=1e-9 * np.abs(ref).max())


def test_modal_stepping_equals_dense_exact_discretisation():
    """The blocked modal recursion vs the dense FOH map from one expm (independent).

    A slow lightly damped mode, a fast heavily damped one (|mu|^-n would overflow, so
    blocks are short) and a real pole; 5000 steps cross several chunks and blocks with
    a remainder.
    """
    import scipy.linalg

    a = np.array(
        [
            [0.0, 1.0, 0.0, 0.0, 0.0],
            [-0.05, -0.002, 0.3, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, -1700.0, -80.0, 0.5],
            [0.0, 0.2, 0.0, 0.0, -3.0],
        ]
    )
    b = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0], [0.3, -0.2]])
    dt, n = 0.05, 5000
    rng = np.random.default_rng(4)
    u = np.cumsum(rng.normal(size=(n, 2)), axis=0) * 0.01 + np.sin(
        0.3 * np.arange(n)[:, None] * dt
    )
    modal = sg_modal._modal(a, b)
    pr = sg_modal._propagators([modal], None, dt, n_in=2)[0]
    assert 1 < pr.block < n and pr.chunk < n  # several blocks and chunks
    s0 = np.array([0.4, -0.1, 0.02, 0.0, 0.3])
    z = sg_modal._foh_filter(modal, u, dt, modal.vinv_kept @ s0)
    got = (modal.v_kept @ z).real.T
    # dense exact FOH: expm of [[A dt, B dt, 0], [0, 0, I], [0, 0, 0]]
    ns, ni = b.shape
    big = np.zeros((ns + 2 * ni, ns + 2 * ni))
    big[:ns, :ns] = a * dt
    big[:ns, ns : ns + ni] = b * dt
    big[ns : ns + ni, ns + ni :] = np.eye(ni)
    e = scipy.linalg.expm(big)
    phi, g0, g1 = e[:ns, :ns], e[:ns, ns : ns + ni], e[:ns, ns + ni :]
    ref = np.empty((n, ns))
    ref[0] = s0
    for k in range(n - 1):
        ref[k + 1] = phi @ ref[k] + g0 @ u[k] + g1 @ (u[k + 1] - u[k])
    np.testing.assert_allclose(got, ref, atol=1e-10 * np.abs(ref).max())


def bad_schedule(k, c):
    return xr.Dataset(
        {
            "stiffness": (("time", "tmd"), np.atleast_2d(k)),
            "damping": (("time", "tmd"), np.atleast_2d(c)),
            "locked": ((), np.int8(0)),
        },
        coords={"time": [0.0], "tmd": [1, 2, 3]},
    )


def test_rejects_columns_2_and_3_with_different_settings(model):
    eta = random_record(100.0, 0.1)
    case = Case(elevation=eta, schedule=make_schedule([0], [1e5, 1e5, 2e5], [1e4] * 3))
    with pytest.raises(ValueError, match="TMDs 2 and 3 must share K and C"):
        sg.simulate(case, model=model)


def test_rejects_non_positive_stiffness(model):
    eta = random_record(100.0, 0.1)
    case = Case(elevation=eta, schedule=bad_schedule([0.0] * 3, [1e4] * 3))
    with pytest.raises(ValueError, match="stiffness must be positive"):
        sg.simulate(case, model=model)
    with pytest.raises(ValueError, match="stiffness must be positive"):
        sg.simulate_constant(eta, [[-1.0] * 3], [[0.0] * 3], model=model, dt=0.1)


def test_rejects_a_dt_that_aliases_the_fastest_mode(model):
    eta = random_record(100.0, 0.1)
    k = np.full(3, M_TMD * 40.0**2)  # 40 rad/s: dt 0.1 s puts it above Nyquist
    case = Case(elevation=eta, schedule=constant_schedule(k, np.zeros(3)), dt=0.1)
    with pytest.raises(ValueError, match="aliases the fastest mode"):
        sg.simulate(case, model=model)


def test_rejects_periodic_start_with_a_varying_schedule(model):
    eta = random_record(100.0, 0.1)
    case = Case(
        elevation=eta,
        schedule=make_schedule([0, 50], [[1e5] * 3, [2e5] * 3], [1e4] * 3),
    )
    with pytest.raises(ValueError, match="constant schedule"):
        sg.simulate(case, model=model, initial_state="periodic")


def test_output_schema_and_determinism(model):
    eta = random_record(200.0, 0.1)
    k, c = tuned(20.0, 0.1)
    case = Case(
        elevation=eta, schedule=constant_schedule(k, c), dt=0.05, duration=150.0
    )
    a = sg.simulate(case, model=model)
    b = sg.simulate_batch([case, case], model=model)
    assert list(a.data_vars) == list(CHANNELS)
    assert a.time.values[-1] == pytest.approx(150.0)
    assert a.attrs["engine"] == "surrogate"
    assert model.hash in a.attrs["engine_version"]
    assert a.attrs["case_id"] == case.case_id
    assert a.attrs["fidelity"] == "full"
    xr.testing.assert_identical(a, b[0])
    xr.testing.assert_identical(b[0], b[1])
    simple = sg.simulate(
        Case(
            elevation=eta,
            schedule=constant_schedule(k, c),
            fidelity="simplified",
            dt=0.05,
        ),
        model=model,
    )
    assert simple.attrs["fidelity"] == "simplified"
    np.testing.assert_allclose(a.SStC2_ZQ, a.SStC3_ZQ)


def test_drag_is_relinearised_per_window_of_a_changing_sea(model):
    """A calm half then a storm half: per-window drag damps the calm half less."""
    calm = random_record(1200.0, 0.1, hs=2.0, tp=9.0, seed=8).values
    storm = random_record(1200.0, 0.1, hs=10.0, tp=14.0, seed=9).values
    eta = xr.DataArray(
        np.concatenate([calm, storm]),
        dims="time",
        coords={"time": np.arange(2 * calm.size) * 0.1},
    )
    k, c = tuned(20.0, 0.1)
    case = Case(elevation=eta, schedule=constant_schedule(k, c), dt=0.1)
    whole = sg.simulate(case, model=model, drag_window=None)
    windowed = sg.simulate(case, model=model, drag_window=300.0)
    huge = sg.simulate(case, model=model, drag_window=1e5)
    xr.testing.assert_identical(whole.PtfmHeave, huge.PtfmHeave)
    first = slice(300.0, 1200.0)
    assert (
        windowed.PtfmHeave.sel(time=first).std() > whole.PtfmHeave.sel(time=first).std()
    )
    assert "per 300 s window" in windowed.attrs["drag_linearisation"]


# --- locked TMDs and the stroke limit --------------------------------------------------------


def test_locked_run_reproduces_the_locked_free_decay_periods(model):
    """A locked-TMD run's free oscillation after a wave burst has the characterization's
    free-decay periods (RK4 decay of the hull with the TMD masses riding along)."""
    from fowtwin.characterization.decay import (
        free_decay_dataset,
        zero_upcrossing_period,
    )
    from fowtwin.engines import locked_schedule

    out = sg.simulate(
        Case(burst_elevation(600.0), locked_schedule(), dt=0.05), model=model
    )
    assert out.attrs["tmd_locked"] == 1
    for n in (1, 2, 3):
        np.testing.assert_array_equal(out[f"SStC{n}_ZQ"].values, 0.0)
        np.testing.assert_array_equal(out[f"SStC{n}_Fzi"].values, 0.0)
    decay = free_decay_dataset(
        model, heave_amplitude=2.0, pitch_amplitude=3.0, duration=600.0, dt=0.02
    )
    tail = out["time"].values > 150.0
    for dof, ch in (("heave", "PtfmHeave"), ("pitch", "PtfmPitch")):
        x = out[ch].values[tail]
        period = zero_upcrossing_period(x - x.mean(), 0.05)
        assert period == pytest.approx(float(decay["period"].sel(dof=dof)), rel=0.01)


def test_stroke_limit_excursions_are_flagged(model, caplog):
    k = (2 * np.pi / 10.0) ** 2 * M_TMD
    case = Case(
        random_record(600.0, 0.1, hs=6.3, tp=10.0),
        constant_schedule([k] * 3, [2 * 0.02 * np.sqrt(k * M_TMD)] * 3),
        dt=0.1,
    )
    free = sg.simulate(case, model=model)
    peak = float(np.abs(free["SStC1_ZQ"].values).max())
    with caplog.at_level("WARNING"):
        flagged = sg.simulate(case, model=model, stroke_limit=0.5 * peak)
    assert flagged.attrs["stroke_limit_m"] == pytest.approx(0.5 * peak)
    assert flagged.attrs["stroke_excursions"][0] > 0
    assert flagged.attrs["stroke_max_m"][0] == pytest.approx(peak)
    assert "no end stops" in caplog.text
    calm = sg.simulate(case, model=model, stroke_limit=2 * peak)
    assert calm.attrs["stroke_excursions"] == [0, 0, 0]
