"""Sea-state detection: PSSC, CSSC and FSSC detectors and the objective of eq. 7.

At evaluation instants t_k every ``update_interval`` seconds a detector estimates the sea
state from the zero up-crossing waves of a window around t_k (section "SS detection scheme
and optimization" of the reference study [1]_, eqs 3-7, fig 5):

* **PSSC** (past): waves of the past window (t − P1, t], weight w = 1.
* **CSSC** (current): the same window with the polynomial weight of eqs 3-6,
  ``w(τ) = a τ² + b τ`` (c = 0), τ = t_end − (t − P1) the wave's time since the window
  start, ``b = 2 P2 / P1`` (eq. 6) and ``a = (1 − b P1) / P1²`` (eq. 5), so that w = 0 at the
  window start, w = 1 at "now", and P2 = 1/2 is the linear weight τ / P1.
* **FSSC** (future): the CSSC window plus the forecast waves of (t, t + P3], each with the
  constant weight P4 = w_F. The forecast comes from a ``forecast`` callable
  (see :func:`designed_forecast`, the study's assumption that the forecast is the designed
  wave train itself), so a real wave predictor can be plugged in.

**Which time places a wave in a window.** A wave is known once it is complete, so a wave
belongs to a window, and gets its weight, by its *end* crossing time t_end: it is in the past
window when t − P1 < t_end ≤ t and in the future window when t < t_end ≤ t + P3.

**How weights enter.** The estimates are the weighted significant statistics of
:func:`fowtwin.waves.significant_wave_statistics`: waves ranked by height, the "highest third"
is the highest waves whose cumulative weight reaches one third of the window's total weight
(the boundary wave enters with the fraction that fills it), and Hs (H1/3) and Te (T1/3, the
study's T_s "average of the third biggest wave period") are the weighted means of height and
period over that third. Weight therefore acts like a number of copies of a wave.

**Too few waves.** When a window holds fewer than ``min_waves`` (default 3) waves with
positive weight, the previous instant's estimate is held (flag ``estimate_held``); instants
before the first valid estimate are NaN and are left out of eq. 7 (their number is in the
flag). No NaN reaches the objective.

**Objective (eq. 7).** C = (1/N) Σ_k ½ (|Hs_k − Hs_target,k| + |Te_k − Tp_target,k|) over the
N evaluation instants with an estimate, the designed Hs(t), Tp(t) of the test taken at t_k.
The ``‖·‖`` of eq. 7 is read as the absolute value at each instant (a two-norm of a scalar);
the unit mix (m + s) is the study's.

Speed: a detector is evaluated at all instants at once. The candidate waves of every instant
(the widest past and future windows of the search) are ranked by height once
(:class:`WindowedWaves`); a detector then only computes weights and cumulative sums on that
(instants × candidates) matrix, with no sorting. The GA's objective
(:class:`DetectionObjective`) works on blocks of instants that keep only the candidates a
past window can weigh (:class:`~fowtwin.detection.blocks.RowBlock`, one compact layout per
window level), which gives bit-identical values several times faster.

References
----------
.. [1] The reference study, "Digital Twin Model Development for Mitigating Floating Offshore
   Wind Turbine Motions Due to Wave Actions", eqs 3-7, Tables 2-3, figs 5-6.
"""

from fowtwin.detection.detectors import (
    FORECASTS,
    PARAMETER_UNITS,
    SCHEMES,
    DetectionObjective,
    WindowedWaves,
    designed_forecast,
    detect,
    evaluation_instants,
    ga_evaluator,
    objective,
    polynomial_weight,
)
from fowtwin.detection.outputs import (
    best_parameters,
    detection_dataset,
    scheme_label,
    table3,
)

__all__ = [
    "FORECASTS",
    "PARAMETER_UNITS",
    "SCHEMES",
    "DetectionObjective",
    "WindowedWaves",
    "designed_forecast",
    "detect",
    "detection_dataset",
    "evaluation_instants",
    "ga_evaluator",
    "objective",
    "polynomial_weight",
    "best_parameters",
    "scheme_label",
    "table3",
]
