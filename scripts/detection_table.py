"""Snakemake script: Table 3 (best detector parameters and objective) as CSV and Markdown."""

from fowtwin.detection import write_table3
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
write_table3(snakemake.input.detections, snakemake.output.csv, snakemake.output.md)
