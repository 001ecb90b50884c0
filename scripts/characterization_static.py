"""Snakemake script: static equilibrium of the model -> Table 6 analogue (CSV + Markdown)."""

from fowtwin.characterization import static_table
from fowtwin.io import read_dataset, write_table
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
table = static_table(read_dataset(snakemake.input.model, required=["equilibrium"]))
write_table(table, snakemake.output.csv, md_path=snakemake.output.md)
