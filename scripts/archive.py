"""Snakemake script: the study archive (outputs, config, provenance, SHA-256 manifest)."""

from fowtwin.archive import collect_provenance, recorded_upstream, write_archive
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
paths, jobs = recorded_upstream(snakemake.input.files)
cfg = snakemake.params.config
prov = collect_provenance(paths, config=cfg, repo=snakemake.params.repo, jobs=jobs)
write_archive(
    snakemake.output.archive, {p: p for p in paths}, config=cfg, provenance=prov
)
