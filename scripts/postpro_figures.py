"""Snakemake script: figs 14-18 of one test (fixed-case split, RAO, ratios, steepness)."""

from fowtwin.io import read_dataset
from fowtwin.logs import script_logger
from fowtwin.plots import postpro as fp
from fowtwin.plots import save_figure

script_logger(snakemake.log[0])
i, o = snakemake.input, snakemake.output
resp, test = read_dataset(i.responses), read_dataset(i.test)
save_figure(fp.fig14_split_response(read_dataset(i.fixed), test), o.fig14)
save_figure(fp.fig15_rao(resp), o.fig15)
save_figure(fp.fig16_ratio_vs_fixed(resp), o.fig16)
save_figure(fp.fig17_steepness(read_dataset(i.steepness)), o.fig17)
save_figure(fp.fig18_fssc_vs_cssc(resp), o.fig18)
