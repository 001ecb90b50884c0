"""Snakemake script: summary figure of one sweep."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.sweeps import sweep_summary

script_logger(snakemake.log[0])
agg = snakemake.params.aggregate
names = [f"{v}_{agg['statistic']}" for v in agg["variables"]]
fig = sweep_summary(
    read_dataset(snakemake.input.dataset),
    summaries=names,
    title=f"sweep '{snakemake.params.name}'",
)
save_figure(fig, snakemake.output.figure)
