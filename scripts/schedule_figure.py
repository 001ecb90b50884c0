"""Snakemake script: fig. 9, K and C over time of every controller on one test."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.schedule import fig09_kc_schedule

script_logger(snakemake.log[0])
names = snakemake.params.controllers
scheds = {
    c: read_dataset(p) for c, p in zip(names, snakemake.input.schedules, strict=True)
}
save_figure(
    fig09_kc_schedule(scheds, read_dataset(snakemake.input.test)),
    snakemake.output.figure,
)
