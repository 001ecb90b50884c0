"""Random-frequency synthesis of irregular wave trains from a JONSWAP spectrum ([1]_,
"Wave calibration"; spectrum of [2]_).

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine): Table 1, wave
   synthesis of the basin calibration.
.. [2] K. Hasselmann et al., "Measurements of wind-wave growth and swell decay during the
   Joint North Sea Wave Project (JONSWAP)", Ergänzungsheft zur Deutschen Hydrographischen
   Zeitschrift, Reihe A, no. 12, 1973.
"""

from __future__ import annotations

import zlib

import numpy as np
import xarray as xr

from fowtwin.waves.spectrum import cutoff_frequencies, jonswap

__all__ = [
    "sea_state_train",
    "sea_state_trains",
    "synthesis_components",
    "synthesize",
]


def _rng_for(seed, sea_state):
    """Generator for one (seed, sea-state name) pair, independent of the other pairs."""
    return np.random.default_rng([int(seed), zlib.crc32(str(sea_state).encode())])


def synthesis_components(
    hs,
    tp,
    gamma,
    f_low,
    f_high,
    *,
    n_components=500,
    alpha=320.0,
    amplitude_factor=1.0,
    rng,
):
    """Random frequencies, amplitudes and phases of a JONSWAP sea (eq. 1, d components).

    ``n_components`` frequencies are drawn uniformly at random between the cut-offs (the
    study's "random selection of frequencies ... with a discretization value of d = 500")
    and sorted. Each represents the band between the midpoints to its neighbours (the first
    and last band end at the cut-offs), so the bands tile [f_low, f_high] exactly and the
    amplitudes ``a_i = sqrt(2 S(f_i) Δf_i)`` carry the band's variance. Random frequencies
    keep the train from repeating itself (a uniform grid of 500 lines would repeat after
    1/Δf ≈ 30 min). Phases are uniform on [0, 2π).

    Parameters
    ----------
    hs, tp, gamma : float
        JONSWAP parameters. [m], [s], [-]
    f_low, f_high : float
        Cut-off frequencies. [Hz]
    n_components : int
        d, number of components. [-]
    alpha : float
        α of eq. 1 before scaling. [-]
    amplitude_factor : float
        Multiplies every amplitude (C_cal when the basin paddle command is wanted). [-]
    rng : numpy.random.Generator or int
        Random source (or a seed for ``numpy.random.default_rng``).

    Returns
    -------
    xarray.Dataset
        ``component_frequency`` [Hz], ``component_amplitude`` [m], ``component_phase`` [rad]
        on dim ``component``.
    """
    rng = np.random.default_rng(rng)
    f = np.sort(rng.uniform(f_low, f_high, n_components))
    phase = rng.uniform(0.0, 2 * np.pi, n_components)
    edges = np.concatenate([[f_low], 0.5 * (f[1:] + f[:-1]), [f_high]])
    df = np.diff(edges)
    amp = amplitude_factor * np.sqrt(2.0 * jonswap(f, hs, tp, gamma, alpha=alpha) * df)
    return xr.Dataset(
        {
            "component_frequency": ("component", f),
            "component_amplitude": ("component", amp),
            "component_phase": ("component", phase),
        },
        coords={"component": np.arange(n_components)},
    )


def synthesize(components, time, *, chunk=4096):
    """Wave elevation η(t) = Σ a_i cos(2π f_i t + φ_i) of harmonic components.

    For a uniform time grid the sum is evaluated block by block as
    Re[E_k · (a ⊙ exp(i(ω t_b + φ)))], with E_k = exp(iω k Δt) tabulated once for the
    offsets k of one block and t_b the block's first time: one complex matrix-vector product
    per block instead of a cosine per sample and component. Blocks start at multiples of
    ``chunk`` samples, so a record is exactly the prefix of any longer record of the same
    components. Non-uniform times fall back to the direct sum.

    Parameters
    ----------
    components : xarray.Dataset
        From :func:`synthesis_components`.
    time : array-like
        Sample times. [s]
    chunk : int
        Samples per block (bounds memory to chunk × components). [-]

    Returns
    -------
    xarray.DataArray
        ``Wave1Elev`` on dim ``time``. [m]
    """
    t = np.asarray(time, dtype=float)
    f = components["component_frequency"].values
    a = components["component_amplitude"].values
    ph = components["component_phase"].values
    w = 2 * np.pi * f
    eta = np.empty_like(t)
    dt = t[1] - t[0] if t.size > 1 else 0.0
    uniform = t.size > 1 and np.allclose(
        np.diff(t), dt, rtol=0, atol=1e-9 * max(1.0, dt)
    )
    if uniform:
        k = np.arange(min(chunk, t.size))
        rot = np.exp(1j * np.outer(k * dt, w))
        for i in range(0, t.size, chunk):
            n = min(chunk, t.size - i)
            base = a * np.exp(1j * (w * (t[0] + i * dt) + ph))
            eta[i : i + n] = (rot[:n] @ base).real
    else:
        for i in range(0, t.size, chunk):
            tt = t[i : i + chunk]
            eta[i : i + chunk] = np.cos(np.outer(tt, w) + ph) @ a
    return xr.DataArray(eta, coords={"time": t}, dims="time", name="Wave1Elev")


def sea_state_train(
    sea_state,
    spec,
    *,
    seed,
    duration,
    dt,
    n_components=500,
    alpha=320.0,
    cutoff="table",
    cutoff_fraction=0.001,
    apply_c_cal=False,
):
    """Wave train of one sea-state block for one seed.

    The components depend only on (seed, sea-state name, spectrum settings), never on the
    duration, so the 1 h train of a seed is exactly the first hour of its 3 h train.

    Parameters
    ----------
    sea_state : str
        Block name (enters the random stream).
    spec : Mapping
        ``Hs`` [m], ``Tp`` [s], ``gamma`` [-], ``f_low``/``f_high`` [Hz], ``c_cal`` [-].
    seed : int
        Wave seed. [-]
    duration, dt : float
        Record length and sample step; the record has ``round(duration/dt)`` samples from 0.
        [s]
    n_components, alpha, cutoff, cutoff_fraction, apply_c_cal
        See :func:`synthesis_components` and :func:`cutoff_frequencies`. ``cutoff`` is
        ``"table"`` (Table 1 values) or ``"rule"``. ``apply_c_cal`` multiplies amplitudes by
        ``c_cal`` (our reading: C_cal is the gain applied to the basin's paddle command so the
        measured sea reaches the target Hs; a numerical twin, which has no paddle losses, sees
        the target sea, hence the default False).

    Returns
    -------
    xarray.Dataset
        ``Wave1Elev`` on ``time`` plus the components and scalar ``f_low_used``,
        ``f_high_used``.
    """
    f_low, f_high = _cutoffs(spec, cutoff, cutoff_fraction, alpha)
    comps = synthesis_components(
        spec["Hs"],
        spec["Tp"],
        spec["gamma"],
        f_low,
        f_high,
        n_components=n_components,
        alpha=alpha,
        amplitude_factor=spec.get("c_cal", 1.0) if apply_c_cal else 1.0,
        rng=_rng_for(seed, sea_state),
    )
    n = int(round(duration / dt))
    time = np.arange(n) * dt
    ds = comps.assign(Wave1Elev=synthesize(comps, time))
    ds["f_low_used"] = f_low
    ds["f_high_used"] = f_high
    ds.attrs.update(sea_state=str(sea_state), seed=int(seed), dt=float(dt))
    return ds


def sea_state_trains(sea_state, spec, *, seed, durations, **synthesis):
    """The trains of one sea-state block and seed for several record lengths at once.

    The components depend only on (seed, sea-state name, spectrum settings), so each shorter
    train is exactly the leading part of the longest one: it is synthesised once and cut.

    Parameters
    ----------
    sea_state, spec, seed
        As for :func:`sea_state_train`.
    durations : Mapping
        Label (e.g. ``"1h"``) -> record length. [s]
    **synthesis
        ``dt`` and the other keywords of :func:`sea_state_train`.

    Returns
    -------
    dict
        Label -> train dataset, as :func:`sea_state_train` would return for that length.
    """
    dt = synthesis["dt"]
    longest = max(durations.values())
    full = sea_state_train(sea_state, spec, seed=seed, duration=longest, **synthesis)
    return {
        label: full.isel(time=slice(0, int(round(length / dt))))
        for label, length in durations.items()
    }


def _cutoffs(spec, cutoff, fraction, alpha):
    if cutoff == "table":
        return float(spec["f_low"]), float(spec["f_high"])
    if cutoff == "rule":
        return cutoff_frequencies(
            spec["Hs"], spec["Tp"], spec["gamma"], fraction=fraction, alpha=alpha
        )
    raise ValueError(f"cutoff must be 'table' or 'rule', got {cutoff!r}")
