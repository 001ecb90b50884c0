"""Figures of the reproduction, one module per stage.

Each ``fig*`` function takes datasets and returns a matplotlib Figure;
:func:`save_figure` writes it atomically as a PNG without timestamps.
Importing this package selects matplotlib's non-interactive ``Agg`` backend before any module
imports ``pyplot``, so the figures render the same on a desktop, in CI and on a cluster.

=====================================  ==========================================
module                                 figures of the reference study [1]_
=====================================  ==========================================
:mod:`fowtwin.plots.waves`             figs 1-4 (record length, Hs/Tp, test design)
:mod:`fowtwin.plots.detection`         fig 6 (designed Tp against estimated Te)
:mod:`fowtwin.plots.ga`                GA convergence (not in the study)
:mod:`fowtwin.plots.lookup`            fig 8 (wave region of the lookup GA)
:mod:`fowtwin.plots.schedule`          fig 9 (K and C schedules)
:mod:`fowtwin.plots.characterization`  figs 12-13 (mooring offset, free decays)
:mod:`fowtwin.plots.postpro`           figs 14-18 (split response, RAO, ratios, steepness)
:mod:`fowtwin.plots.sweeps`            sweep summaries (not in the study)
:mod:`fowtwin.plots.forecast`          forecast error and value (not in the study)
=====================================  ==========================================

References
----------
.. [1] The reference study, "Digital Twin Model Development for Mitigating Floating
   Offshore Wind Turbine Motions Due to Wave Actions".
"""

import matplotlib

matplotlib.use("Agg")

from fowtwin.plots._common import save_figure  # noqa: E402  (after the backend choice)

__all__ = ["save_figure"]
