"""Snakemake script: Table 7, energy-weighted FSSC/CSSC bin ratios per sea state and DOF."""

from fowtwin.io import read_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.postpro import weighted_table

script_logger(snakemake.log[0])
table = weighted_table(read_dataset(snakemake.input.responses))
write_table(
    table, snakemake.output.csv, md_path=snakemake.output.md, float_format="%.3f"
)
