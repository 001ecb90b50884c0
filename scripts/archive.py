"""Snakemake script: the study archive (outputs, config, provenance, SHA-256 manifest)."""

from fowtwin.archive import collect_provenance, write_archive
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
files = {str(p): str(p) for p in snakemake.input.files}
cfg = snakemake.params.config
prov = collect_provenance(files.values(), config=cfg, repo=snakemake.params.repo)
write_archive(snakemake.output.archive, files, config=cfg, provenance=prov)
