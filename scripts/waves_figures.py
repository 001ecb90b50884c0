"""Snakemake script: figures 1-4 of the wave stage."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots import waves as plots

script_logger(snakemake.log[0])
i, o = snakemake.input, snakemake.output
conv, spectra = read_dataset(i.convergence), read_dataset(i.spectra)
save_figure(plots.fig01_duration_error(conv), o.fig01)
save_figure(plots.fig02_hs_short_reference(conv, spectra), o.fig02)
save_figure(plots.fig03_tp_short_reference(conv, spectra), o.fig03)
tests = {
    name: read_dataset(p)
    for name, p in zip(snakemake.params.tests, i.tests, strict=True)
}
save_figure(plots.fig04_test_design(tests), o.fig04)
