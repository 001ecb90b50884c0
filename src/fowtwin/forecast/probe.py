"""Virtual upstream wave probe: the project's long-crested seas evaluated at x = −L ([1]_).

The synthesis (:mod:`fowtwin.waves.synthesis`) knows every harmonic component at the
platform's reference point x = 0. Long-crested waves travelling along +x (wave heading 0,
from upstream towards the hull) are η(x, t) = Σ a_i cos(ω_i t − k_i x + φ_i), k_i from the
finite-depth dispersion relation, so a probe at x = −L, L ≥ 0 upstream, records
Σ a_i cos(ω_i t + k_i L + φ_i): the hull sees each component L / c_p,i later.

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study: "Wave Frequency Spectrum
   Generation" (eq. 1) and "SS-Varying Test Description" (fig. 4).
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from fowtwin.forecast.dispersion import group_velocity, wavenumber
from fowtwin.waves import block_layout, ramp_weights, sea_state_train, synthesize

__all__ = ["component_hs", "probe_elevation", "probe_test_train"]

#: Samples per chunk of the direct (per-component weighted) sum in ramps.
_CHUNK = 2048


def _check_distance(distance_m):
    if not np.isfinite(distance_m) or distance_m < 0:
        raise ValueError(
            f"distance_m = {distance_m!r} m must be finite and >= 0 (upstream distance)"
        )
    return float(distance_m)


def component_hs(components):
    """Spectral significant height H_m0 = 4 sqrt(Σ a_i² / 2) of a component set. [m]"""
    a = components["component_amplitude"].values
    return float(4.0 * np.sqrt(0.5 * np.sum(a**2)))


def _noise(shape, std, noise_fraction, rng):
    if noise_fraction < 0 or not np.isfinite(noise_fraction):
        raise ValueError(f"noise_fraction = {noise_fraction!r} must be finite and >= 0")
    if noise_fraction == 0:
        return 0.0
    if rng is None:
        raise ValueError("noise_fraction > 0 needs rng= (a seed or numpy Generator)")
    return np.random.default_rng(rng).standard_normal(shape) * std


def _attrs(distance_m, depth_m, noise_fraction):
    return {
        "probe_distance_m": distance_m,
        "water_depth_m": float(depth_m),
        "noise_fraction": float(noise_fraction),
        "wave_heading_deg": 0.0,
    }


def probe_elevation(
    components, time, *, distance_m, depth_m, noise_fraction=0.0, hs=None, rng=None
):
    """Elevation recorded by a virtual probe L upstream of the hull.

    η_p(t) = Σ a_i cos(ω_i t + k_i L + φ_i) (+ noise), evaluated with
    :func:`fowtwin.waves.synthesize` on the components with phases φ_i + k_i L, so a probe
    at L = 0 reproduces the hull train bit for bit.

    Parameters
    ----------
    components : xarray.Dataset
        ``component_frequency`` [Hz], ``component_amplitude`` [m], ``component_phase``
        [rad] (from :func:`fowtwin.waves.synthesis_components`).
    time : array-like
        Sample times. [s]
    distance_m : float
        L, probe distance upstream of the hull along the wave heading, ≥ 0. [m]
    depth_m : float
        h, water depth (the deck's ``water_depth``). [m]
    noise_fraction : float
        Standard deviation of white Gaussian measurement noise as a fraction of Hs. [-]
    hs : float, optional
        Hs that scales the noise; default the components' H_m0 (:func:`component_hs`). [m]
    rng : numpy.random.Generator or int, optional
        Noise source; required when ``noise_fraction`` > 0.

    Returns
    -------
    xarray.DataArray
        ``probe_elevation`` on dim ``time``. [m]

    Raises
    ------
    ValueError
        If ``distance_m`` is negative or not finite, ``depth_m`` is not > 0,
        ``noise_fraction`` is negative, or noise is asked for without ``rng``.
    """
    L = _check_distance(distance_m)
    f = components["component_frequency"]
    k = np.asarray(wavenumber(f.values, depth_m))
    shifted = components.assign(component_phase=components["component_phase"] + k * L)
    eta = synthesize(shifted, time).values
    if noise_fraction:
        std = noise_fraction * (component_hs(components) if hs is None else hs)
        eta = eta + _noise(eta.shape, std, noise_fraction, rng)
    else:
        _noise(eta.shape, 0.0, noise_fraction, rng)
    return xr.DataArray(
        eta,
        coords={"time": np.asarray(time, dtype=float)},
        dims="time",
        name="probe_elevation",
        attrs=_attrs(L, depth_m, noise_fraction),
    )


def _block_probe(comps, time, i0, i1, n, dt, starts, ramp_s, k_block, L, depth_m):
    """Probe contribution of one block: Σ_i a_i w_k(t + L/c_g,i) cos(ω_i(t − T_k) + k_i L + φ_i)."""
    f = comps["component_frequency"].values
    a = comps["component_amplitude"].values
    kk = np.asarray(wavenumber(f, depth_m))
    delay = L / np.asarray(group_velocity(f, depth_m)) if L > 0 else np.zeros_like(f)
    d_lo, d_hi = float(delay.min()), float(delay.max())
    j0 = max(0, i0 - int(np.ceil(d_hi / dt)))
    j1 = min(n, i1 - int(np.floor(d_lo / dt)))
    local = (np.arange(j0, j1) - i0) * dt
    t = time[j0:j1]
    phase = comps["component_phase"].values + kk * L
    base = synthesize(comps.assign(component_phase=("component", phase)), local).values
    w_lo = ramp_weights(t + d_lo, starts, ramp_s)[k_block]
    if d_hi == d_lo:
        return j0, j1, w_lo * base
    w_hi = ramp_weights(t + d_hi, starts, ramp_s)[k_block]
    breaks = np.concatenate([starts, starts + ramp_s])
    inside = (
        (breaks[None, :] > (t + d_lo)[:, None])
        & (breaks[None, :] < (t + d_hi)[:, None])
    ).any(1)
    uniform = (w_lo == w_hi) & ~inside
    out = np.where(uniform, w_lo * base, 0.0)
    idx = np.flatnonzero(~uniform)
    omega = 2 * np.pi * f
    for c in range(0, idx.size, _CHUNK):
        ii = idx[c : c + _CHUNK]
        shifted = (t[ii][:, None] + delay[None, :]).ravel()
        w = ramp_weights(shifted, starts, ramp_s)[k_block].reshape(ii.size, f.size)
        out[ii] = (w * np.cos(np.outer(local[ii], omega) + phase)) @ a
    return j0, j1, out


def probe_test_train(
    sea_states,
    sequence,
    block_s,
    *,
    ramp_s,
    seed,
    dt,
    distance_m,
    depth_m,
    noise_fraction=0.0,
    rng=None,
    **synthesis,
):
    """Virtual-probe record of a sea-state-varying test (:func:`fowtwin.waves.test_train`).

    The hull train is Σ_k w_k(t) η_k(t − T_k), block trains weighted by the N1/N2 ramps.
    At the probe, each component keeps its phase shift k_i L and its block weight is
    advected with the component's own group velocity:
    η_p(t) = Σ_k Σ_i w_k(t + L / c_g,i) a_i cos(ω_i (t − T_k) + k_i L + φ_i).

    Parameters
    ----------
    sea_states, sequence, block_s, ramp_s, seed, dt
        As for :func:`fowtwin.waves.test_train`.
    distance_m : float
        L, probe distance upstream, ≥ 0. [m]
    depth_m : float
        h, water depth. [m]
    noise_fraction : float
        Noise standard deviation as a fraction of the probe's Hs(t) (``Hs_probe``). [-]
    rng : numpy.random.Generator or int, optional
        Noise source; required when ``noise_fraction`` > 0.
    **synthesis
        ``n_components``, ``alpha``, ``cutoff``, ``cutoff_fraction``, ``apply_c_cal``
        of :func:`fowtwin.waves.sea_state_train` (which rejects any other name), as
        given to :func:`fowtwin.waves.test_train`.

    Returns
    -------
    xarray.Dataset
        ``probe_elevation`` [m] and ``Hs_probe`` [m] (the designed Hs blended with each
        block's weight advected at its peak group velocity) on ``time``, the same time grid
        as the hull train.

    Raises
    ------
    ValueError
        As for :func:`probe_elevation`.

    Notes
    -----
    Approximation: advecting the modulation w_k with c_g,i is the first-order envelope (WKB)
    result for a slowly modulated wave a w(t) cos(ωt); it neglects the dispersive spreading
    of the ramp (second order, ∝ L dc_g/dω / h²). It is exact inside the blocks (w = 1 or 0
    over the whole delay spread), exact for L = 0 (the probe then equals the hull train
    bit for bit), and only the samples whose delayed window straddles a ramp are summed
    component by component.
    """
    L = _check_distance(distance_m)
    starts, _, time, spans = block_layout(block_s, len(sequence), ramp_s=ramp_s, dt=dt)
    n = time.size
    eta = np.zeros(n)
    w_peak = np.zeros((len(sequence), n))
    for k, (name, (i0, i1)) in enumerate(zip(sequence, spans, strict=True)):
        spec = sea_states[name]
        comps = sea_state_train(name, spec, seed=seed, duration=dt, dt=dt, **synthesis)[
            ["component_frequency", "component_amplitude", "component_phase"]
        ]
        j0, j1, part = _block_probe(
            comps, time, i0, i1, n, dt, starts, ramp_s, k, L, depth_m
        )
        eta[j0:j1] += part
        d_peak = L / float(group_velocity(1.0 / spec["Tp"], depth_m))
        w_peak[k] = ramp_weights(time + d_peak, starts, ramp_s)[k]
    hs = np.array([sea_states[s]["Hs"] for s in sequence]) @ w_peak
    eta = eta + _noise(n, noise_fraction * hs, noise_fraction, rng)
    return xr.Dataset(
        {
            "probe_elevation": ("time", eta),
            "Hs_probe": ("time", hs),
        },
        coords={"time": time},
        attrs=_attrs(L, depth_m, noise_fraction),
    )
