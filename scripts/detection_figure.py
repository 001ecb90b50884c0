"""Snakemake script: fig 6, designed Tp vs estimated Te of every detector (test 1)."""

from fowtwin.logs import script_logger
from fowtwin.plots.detection import plot_estimated_period

script_logger(snakemake.log[0])
plot_estimated_period(snakemake.input.detections, snakemake.output.figure)
