"""Snakemake script: static equilibrium of the model -> Table 6 analogue (CSV + Markdown)."""

from fowtwin.characterization import static_table
from fowtwin.io import read_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
model = snakemake.input.model
table = static_table(read_dataset(model, required=["equilibrium"]))
prov = {**snakemake.params.provenance, **surrogate_engine_attrs(model)}
write_table(table, snakemake.output.csv, md_path=snakemake.output.md, provenance=prov)
