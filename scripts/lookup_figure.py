"""Snakemake script: fig. 8, the wave region of the lookup GA in every block train."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.lookup import fig08_wave_region

script_logger(snakemake.log[0])
names = snakemake.params.sea_states
trains = {
    s: read_dataset(p) for s, p in zip(names, snakemake.input.trains, strict=True)
}
fig = fig08_wave_region(
    trains, n_waves=snakemake.params.n_waves, ramp_s=snakemake.params.ramp_s
)
save_figure(fig, snakemake.output.figure)
