"""Wave forecasting for the FSSC: a virtual upstream probe and linear deterministic sea-wave
prediction (DSWP) of the hull elevation ([1]_, [2]_, [3]_).

The reference study's FSSC reads the future of the designed wave train (perfect knowledge).
This package builds what a real digital twin has instead: a probe a distance L upstream
along the wave heading, and a causal prediction of the hull elevation from it, valid only
inside the predictable zone.

============================  =========================================================
module                        contents
============================  =========================================================
:mod:`.dispersion`            finite-depth ω² = g k tanh(k h): :func:`wavenumber`,
                              :func:`phase_velocity`, :func:`group_velocity`
:mod:`.probe`                 :func:`probe_elevation` of a component set,
                              :func:`probe_test_train` of a ramped test
:mod:`.dswp`                  :class:`LinearWavePredictor` (streaming ``update`` /
                              ``predict``), :func:`predict_record` (batch),
                              :func:`forecast_error` (error vs horizon),
                              :func:`predictable_zone`, :func:`significant_band`
============================  =========================================================

Assumptions: long-crested linear waves, known heading (0: from the probe to the hull),
constant depth, a probe without its own dynamics.

References
----------
.. [1] "Digital Twin Model Development for Mitigating Floating Offshore Wind Turbine
   Motions Due to Wave Actions", the reference study (FSSC, "SS detection scheme and
   optimization").
.. [2] P. Naaijen, K. Trulsen and E. Blondel-Couprie, "Limits to the extent of the
   spatio-temporal domain for deterministic wave prediction", International
   Shipbuilding Progress 61(3-4), 203-223, 2014, doi:10.3233/ISP-130103.
.. [3] E. F. Morris, H. K. Zienkiewicz and M. R. Belmont, "Short term forecasting of the
   sea surface shape", International Shipbuilding Progress 45(444), 383-400, 1998.
"""

from fowtwin.forecast.dispersion import group_velocity, phase_velocity, wavenumber
from fowtwin.forecast.dswp import (
    DEFAULT_DISTANCE_M,
    DEFAULT_WINDOW_S,
    LinearWavePredictor,
    WavePrediction,
    forecast_error,
    predict_record,
    predictable_zone,
    significant_band,
)
from fowtwin.forecast.probe import component_hs, probe_elevation, probe_test_train

__all__ = [
    "DEFAULT_DISTANCE_M",
    "DEFAULT_WINDOW_S",
    "LinearWavePredictor",
    "WavePrediction",
    "component_hs",
    "forecast_error",
    "group_velocity",
    "phase_velocity",
    "predict_record",
    "predictable_zone",
    "probe_elevation",
    "probe_test_train",
    "significant_band",
    "wavenumber",
]
