"""Snakemake script: steepness statistics (fig 17 data), the study's Table 7 (every controller
v. locked and v. passive, and FSSC/CSSC) and figs 14-18 of the figure test."""

from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.plots import postpro as fp
from fowtwin.plots import save_figure
from fowtwin.postpro import steepness_dataset, weighted_tables
from fowtwin.workflow import provenance_of

script_logger(snakemake.log[0])
i, o, p = snakemake.input, snakemake.output, snakemake.params
resp, test = read_dataset(i.responses), read_dataset(i.test)
write_dataset(
    steepness_dataset(test, window=p.window), o.steepness, provenance=p.provenance
)
table = weighted_tables(resp)  # the responses' provenance is the table's
write_table(
    table,
    o.csv,
    md_path=o.md,
    float_format="%.3f",
    provenance=provenance_of(resp.attrs),
)
save_figure(fp.fig14_split_response(read_dataset(i.locked), test), o.fig14)
save_figure(fp.fig15_rao(resp), o.fig15)
save_figure(fp.fig16_ratio_vs_baselines(resp), o.fig16)
save_figure(fp.fig17_steepness(read_dataset(o.steepness)), o.fig17)
save_figure(fp.fig18_ratio_squares(resp), o.fig18)
