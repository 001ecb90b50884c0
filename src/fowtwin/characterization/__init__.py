"""Characterization tests of the model (paper: "Characterization tests", "TMD set-point
characterization"), run on the surrogate built from the base deck.

* :func:`static_table` - the static equilibrium (Table 6 analogue);
* :func:`mooring_offset_test` - quasi-static surge offsets with the fairlead tension of every
  line (fig 12), heave and pitch re-balanced at each offset;
* :func:`free_decay` / :func:`free_decay_dataset` - free decays in heave and pitch with the
  TMDs locked, HydroDyn's quadratic drag kept nonlinear, periods and damping ratio per cycle
  against cycle amplitude (fig 13);
* :func:`tmd_system_identification` - pink-noise force on each TMD, FFT (Welch) of force and
  stroke, least-squares fit of ``1/H = k - m w^2 + i w c`` per stiffness set-point, and the
  calibration ``f0 = a k^b`` per TMD (eq. 10, Table 5 analogue).
"""

from fowtwin.characterization.decay import (
    cycle_damping,
    free_decay,
    free_decay_dataset,
    zero_upcrossing_period,
)
from fowtwin.characterization.sid import (
    SIDSettings,
    calibration_table,
    fit_sdof,
    pink_noise,
    tmd_system_identification,
)
from fowtwin.characterization.static import mooring_offset_test, static_table

__all__ = [
    "SIDSettings",
    "calibration_table",
    "cycle_damping",
    "fit_sdof",
    "free_decay",
    "free_decay_dataset",
    "mooring_offset_test",
    "pink_noise",
    "static_table",
    "tmd_system_identification",
    "zero_upcrossing_period",
]
