"""Snakemake script: Table 3 (CSV and Markdown) and fig 6 (designed Tp vs estimated Te)."""

from fowtwin.logs import script_logger
from fowtwin.plots.detection import plot_estimated_period
from fowtwin.workflow.detection import write_table3

script_logger(snakemake.log[0])
o = snakemake.output
write_table3(snakemake.input.detections, o.csv, o.md, order=snakemake.params.schemes)
plot_estimated_period(snakemake.params.figure_detections, o.figure)
