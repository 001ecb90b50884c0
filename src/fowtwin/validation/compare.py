"""The surrogate against OpenFAST by frequency band (issue #12).

Every statistic is taken over the analysed record ``t >= lead_in_s`` of a reference run and
of the surrogate driven with that run's own elevation and K/C schedule
(:func:`surrogate_run`):

- the std of each channel: total, low-frequency band (``f < lf_cutoff_hz``: the 28 s pitch
  resonance, the 20 s heave resonance and the slow drift) and wave band, the band values by
  integrating a Welch PSD [1]_ (600 s Hann segments, half overlap) over the band;
- the correlation of the two engines' wave-band signals (FFT band-pass);
- the change of the pitch std from the light to the heavy TMD damping of a sea state, in
  both engines (what the lookup GA decides on);
- for the scheduled case, the K and C that OpenFAST's TMD forces recover per window
  (least squares ``F = K u + C u' + F0``) against the commanded ones.

References
----------
.. [1] Welch, P. D. (1967). The use of fast Fourier transform for the estimation of power
   spectra. IEEE Trans. Audio Electroacoustics 15(2), 70-73. doi:10.1109/TAU.1967.1161901
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr
from scipy import signal

from fowtwin.engines import Case, locked_schedule, make_schedule

__all__ = [
    "COMPARED",
    "TOLERANCES",
    "band_std",
    "compare_case",
    "damping_sensitivity",
    "decay_periods",
    "psd",
    "recovered_gains",
    "reference_case",
    "surrogate_run",
    "validation_table",
    "wave_band_correlation",
]

#: Compared quantity -> channel (the TMD stroke of TMD 1; TMDs 2 and 3 are symmetric).
COMPARED = {
    "surge": "PtfmSurge",
    "heave": "PtfmHeave",
    "pitch": "PtfmPitch",
    "TwrBsMyt": "TwrBsMyt",
    "stroke": "SStC1_ZQ",
}

#: Acceptance of issue #12: |surrogate/OpenFAST - 1| per quantity (total std), the LF
#: pitch std, and the light-to-heavy pitch change [percentage points].
TOLERANCES = {
    "surge": 0.15,
    "heave": 0.10,
    "pitch": 0.10,
    "TwrBsMyt": 0.10,
    "stroke": 0.10,
    "pitch_lf": 0.15,
    "pitch_change_pp": 3.0,
    "decay_period": 0.01,
}

#: Welch segment of the band statistics [s].
SEGMENT_S = 600.0


def psd(x, dt, *, segment_s=SEGMENT_S):
    """One-sided Welch PSD (Hann, half overlap) of a record, mean removed.

    Parameters
    ----------
    x : array (n,)
        Samples [unit].
    dt : float
        Sample step [s].
    segment_s : float
        Segment length [s] (the record length if shorter).

    Returns
    -------
    (f, p) : arrays
        Frequency [Hz] and PSD [unit2 Hz-1].
    """
    x = np.asarray(x, float)
    n = min(x.size, int(round(segment_s / dt)))
    return signal.welch(x - x.mean(), fs=1.0 / dt, nperseg=n, detrend=False)


def band_std(x, dt, lo, hi, *, segment_s=SEGMENT_S):
    """Std of a record within the band ``lo <= f < hi`` [Hz], from its Welch PSD [unit]."""
    f, p = psd(x, dt, segment_s=segment_s)
    sel = (f >= lo) & (f < hi)
    return float(np.sqrt(np.sum(p[sel]) * (f[1] - f[0])))


def wave_band_correlation(a, b, dt, band):
    """Correlation coefficient of two records band-passed to ``band`` [Hz] by FFT mask."""

    def bandpass(x):
        spec = np.fft.rfft(np.asarray(x, float) - np.mean(x))
        f = np.fft.rfftfreq(len(x), dt)
        spec[(f < band[0]) | (f >= band[1])] = 0.0
        return np.fft.irfft(spec, n=len(x))

    return float(np.corrcoef(bandpass(a), bandpass(b))[0, 1])


def reference_case(ref):
    """The :class:`fowtwin.engines.Case` of a compact reference (its own elevation and
    schedule, full rate)."""
    eta = ref["Wave1Elev_input"].rename({"input_time": "time"}).astype(float)
    eta = xr.DataArray(eta.values, coords={"time": eta["time"].values}, dims="time")
    if "locked" in ref and int(ref["locked"]):
        schedule = locked_schedule()
    else:
        schedule = make_schedule(
            ref["schedule_time"].values, ref["stiffness"].values, ref["damping"].values
        )
    dt = float(eta["time"][1] - eta["time"][0])
    return Case(
        eta,
        schedule,
        str(ref.attrs.get("fidelity", "full")),
        dt,
        name=ref.attrs.get("case_name", "case"),
    )


def surrogate_run(ref, model):
    """The surrogate driven with a reference's elevation and K/C, from the deck's initial
    pose as OpenFAST starts (``initial_state="deck"``: the hull at the PRP, at rest, so the
    lead-in transient towards the static equilibrium is the same in both engines), on the
    reference's time grid. (xarray.Dataset)"""
    from fowtwin.engines.surrogate import simulate

    run = simulate(reference_case(ref), model=model, initial_state="deck")
    return (
        run.interp(time=ref["time"].values)
        if run.sizes["time"] != ref.sizes["time"]
        else run
    )


def compare_case(ref, sur, *, lead_in_s, lf_cutoff_hz, wave_band_hz):
    """Rows (one per quantity of :data:`COMPARED`) of std total / LF / wave band in both
    engines, their ratios and the wave-band correlation. (pandas.DataFrame)"""
    sel = ref["time"].values >= lead_in_s
    dt = float(ref["time"][1] - ref["time"][0])
    rows = []
    for quantity, ch in COMPARED.items():
        if ch not in ref or ch not in sur:
            continue
        a = np.asarray(ref[ch].values, float)[sel]
        b = np.asarray(sur[ch].values, float)[sel]
        row = {"quantity": quantity, "channel": ch}
        for tag, x in (("openfast", a), ("surrogate", b)):
            row[f"std_{tag}"] = float(np.std(x))
            row[f"std_lf_{tag}"] = band_std(x, dt, 0.0, lf_cutoff_hz)
            row[f"std_wave_{tag}"] = band_std(x, dt, *wave_band_hz)
        row["ratio"] = row["std_surrogate"] / row["std_openfast"]
        row["ratio_lf"] = row["std_lf_surrogate"] / row["std_lf_openfast"]
        row["ratio_wave"] = row["std_wave_surrogate"] / row["std_wave_openfast"]
        row["corr_wave"] = wave_band_correlation(a, b, dt, wave_band_hz)
        rows.append(row)
    return pd.DataFrame(rows)


def damping_sensitivity(table):
    """Pitch std change from the light to the heavy damping per sea state, both engines.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`validation_table` rows (``sea_state``, ``level``, ``quantity``, ...).

    Returns
    -------
    pandas.DataFrame
        ``sea_state``, ``change_openfast_pct``, ``change_surrogate_pct``, ``difference_pp``.
    """
    pitch = table[
        (table["quantity"] == "pitch") & table["level"].isin(["light", "heavy"])
    ]
    rows = []
    for ss, grp in pitch.groupby("sea_state", sort=False):
        by = grp.set_index("level")
        if not {"light", "heavy"} <= set(by.index):
            continue
        ch = {
            tag: 100.0
            * (by.at["heavy", f"std_{tag}"] / by.at["light", f"std_{tag}"] - 1)
            for tag in ("openfast", "surrogate")
        }
        rows.append(
            {
                "sea_state": ss,
                "change_openfast_pct": ch["openfast"],
                "change_surrogate_pct": ch["surrogate"],
                "difference_pp": ch["surrogate"] - ch["openfast"],
            }
        )
    return pd.DataFrame(rows)


def recovered_gains(ref, *, settle_s=20.0):
    """K and C recovered from OpenFAST's TMD force per schedule window and TMD.

    Least squares ``F = K u + C u' + F0`` on ``SStCn_Fzl``, ``SStCn_ZQ``, ``SStCn_ZQD`` over
    each window after ``settle_s``.

    Returns
    -------
    pandas.DataFrame
        ``window``, ``tmd``, ``stiffness_commanded``, ``stiffness_recovered``,
        ``damping_commanded``, ``damping_recovered`` [N m-1, N s m-1].
    """
    t = ref["time"].values
    starts = ref["schedule_time"].values
    ends = np.append(starts[1:], t[-1] + 1e-9)
    rows = []
    for w, (t0, t1) in enumerate(zip(starts, ends, strict=True)):
        sel = (t >= t0 + settle_s) & (t < t1)
        for i, n in enumerate((1, 2, 3)):
            u = ref[f"SStC{n}_ZQ"].values[sel]
            v = ref[f"SStC{n}_ZQD"].values[sel]
            f = ref[f"SStC{n}_Fzl"].values[sel]
            a = np.column_stack([u, v, np.ones_like(u)])
            (k, c, _), *_ = np.linalg.lstsq(a, f, rcond=None)
            rows.append(
                {
                    "window": w,
                    "tmd": n,
                    "stiffness_commanded": float(ref["stiffness"].values[w, i]),
                    "stiffness_recovered": float(k),
                    "damping_commanded": float(ref["damping"].values[w, i]),
                    "damping_recovered": float(c),
                }
            )
    return pd.DataFrame(rows)


def decay_periods(ref, sur, *, band_hz=(0.02, 0.1), start_s=0.0):
    """Free-decay periods of heave and pitch in both engines (the ``decay`` case).

    Each record, after ``start_s``, is band-passed to ``band_hz`` (which keeps the 20 s
    heave and the 28-29 s pitch modes and drops the 135 s surge mode coupled into pitch) and
    its mean zero up-crossing period taken
    (:func:`fowtwin.characterization.decay.zero_upcrossing_period`).

    Returns
    -------
    pandas.DataFrame
        ``quantity`` (``heave_period``, ``pitch_period``), ``openfast``, ``surrogate`` [s],
        ``ratio``, ``tolerance`` and ``within``.
    """
    from fowtwin.characterization.decay import zero_upcrossing_period

    t = ref["time"].values
    dt = float(t[1] - t[0])
    sel = t >= start_s

    def period(x):
        x = np.asarray(x, float)[sel]
        spec = np.fft.rfft(x - x.mean())
        f = np.fft.rfftfreq(x.size, dt)
        spec[(f < band_hz[0]) | (f > band_hz[1])] = 0.0
        return zero_upcrossing_period(np.fft.irfft(spec, n=x.size), dt)

    rows = []
    for dof, ch in (("heave", "PtfmHeave"), ("pitch", "PtfmPitch")):
        p_of, p_su = period(ref[ch].values), period(sur[ch].values)
        rows.append(
            {
                "quantity": f"{dof}_period",
                "openfast": p_of,
                "surrogate": p_su,
                "ratio": p_su / p_of,
                "tolerance": TOLERANCES["decay_period"],
                "within": abs(p_su / p_of - 1) <= TOLERANCES["decay_period"],
            }
        )
    return pd.DataFrame(rows)


def validation_table(pairs, *, lead_in_s, lf_cutoff_hz, wave_band_hz):
    """All cases' comparison rows.

    Parameters
    ----------
    pairs : Mapping
        Case name -> (reference, surrogate run).
    lead_in_s, lf_cutoff_hz, wave_band_hz
        The ``validation`` config values [s, Hz, Hz].

    Returns
    -------
    pandas.DataFrame
        ``case``, ``sea_state``, ``level`` and the :func:`compare_case` columns, with
        ``tolerance`` and ``within`` (total std; for pitch also the LF band).
    """
    frames = []
    for name, (ref, sur) in pairs.items():
        if name == "decay":  # still water: see decay_periods
            continue
        df = compare_case(
            ref,
            sur,
            lead_in_s=lead_in_s,
            lf_cutoff_hz=lf_cutoff_hz,
            wave_band_hz=wave_band_hz,
        )
        ss, _, level = name.partition("_")
        df.insert(0, "level", level if level in ("light", "heavy") else name)
        df.insert(0, "sea_state", ss if level in ("light", "heavy") else "")
        df.insert(0, "case", name)
        frames.append(df)
    table = pd.concat(frames, ignore_index=True)
    tol = table["quantity"].map(TOLERANCES)
    table["tolerance"] = tol
    ok = (table["ratio"] - 1).abs() <= tol
    is_pitch = table["quantity"] == "pitch"
    ok &= ~is_pitch | ((table["ratio_lf"] - 1).abs() <= TOLERANCES["pitch_lf"])
    table["within"] = ok
    return table
