"""Snakemake script: normalised RMS forecast error vs horizon per sea state and test."""

from fowtwin.logs import script_logger
from fowtwin.plots.forecast import plot_forecast_error

script_logger(snakemake.log[0])
plot_forecast_error(snakemake.input.forecasts, snakemake.output.figure)
