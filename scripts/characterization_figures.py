"""Snakemake script: figures 12 (mooring offset test) and 13 (free decays)."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.characterization import fig12_mooring_offset, fig13_free_decay

script_logger(snakemake.log[0])
save_figure(
    fig12_mooring_offset(read_dataset(snakemake.input.offset)), snakemake.output.fig12
)
save_figure(
    fig13_free_decay(read_dataset(snakemake.input.decay)), snakemake.output.fig13
)
