"""Snakemake script: static position (Table 6), mooring offset test and free decays of the
model with locked TMDs, and figs 12-13 (fowtwin.workflow.characterization)."""

from fowtwin.logs import script_logger
from fowtwin.workflow.characterization import run_characterization_tests

script_logger(snakemake.log[0])
p = snakemake.params
run_characterization_tests(
    snakemake.input.model,
    dict(snakemake.output.items()),
    offset=p.offset,
    free_decay=p.free_decay,
    deck_dir=p.deck_dir,
    provenance={
        "static": p.static_provenance,
        "offset": p.offset_provenance,
        "decay": p.decay_provenance,
    },
)
