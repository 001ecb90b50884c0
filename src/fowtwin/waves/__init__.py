"""Irregular waves: JONSWAP spectra, random-frequency synthesis, ramped test trains, spectral
estimates and zero up-crossing statistics (Table 1, eqs. 1-2 and figs 1-4 of [1]_).

The package is split by concept; its public functions are re-exported here, so
``from fowtwin.waves import jonswap`` is the one way to reach them:

============================  =========================================================
module                        contents
============================  =========================================================
:mod:`.spectrum`              :func:`jonswap` (eq. 1), cut-offs, :func:`spectra_dataset`
:mod:`.synthesis`             random-frequency components, :func:`sea_state_train`
:mod:`.trains`                ramped sea-state-varying tests, :func:`test_train`
:mod:`.statistics`            Welch estimates, eq. 2 convergence, zero up-crossing waves
============================  =========================================================

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (model tests in the W2 basin of the
   Advanced Structures and Composites Center, University of Maine).
.. [2] K. Hasselmann et al., "Measurements of wind-wave growth and swell decay during the
   Joint North Sea Wave Project (JONSWAP)", Ergänzungsheft zur Deutschen Hydrographischen
   Zeitschrift, Reihe A, no. 12, 1973.
.. [3] Y. Goda, "Random Seas and Design of Maritime Structures", 3rd ed., World
   Scientific, 2010, doi:10.1142/7425.
"""

from fowtwin.waves.spectrum import (
    cutoff_frequencies,
    jonswap,
    jonswap_alpha,
    spectra_dataset,
)
from fowtwin.waves.statistics import (
    band_moment,
    convergence_dataset,
    duration_convergence,
    peak_period,
    significant_wave_statistics,
    spectral_estimate,
    zero_upcrossing_waves,
)
from fowtwin.waves.synthesis import (
    sea_state_train,
    sea_state_trains,
    synthesis_components,
    synthesize,
)
from fowtwin.waves.trains import block_layout, ramp_weights, test_train

__all__ = [
    "block_layout",
    "band_moment",
    "convergence_dataset",
    "cutoff_frequencies",
    "duration_convergence",
    "jonswap",
    "jonswap_alpha",
    "peak_period",
    "ramp_weights",
    "sea_state_train",
    "sea_state_trains",
    "significant_wave_statistics",
    "spectra_dataset",
    "spectral_estimate",
    "synthesis_components",
    "synthesize",
    "test_train",
    "zero_upcrossing_waves",
]
