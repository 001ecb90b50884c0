"""Snakemake script: heave and pitch free decays with locked TMDs -> free_decay.nc."""

from fowtwin.characterization import free_decay_dataset
from fowtwin.io import write_dataset
from fowtwin.logs import script_logger
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
p = snakemake.params.free_decay
ds = free_decay_dataset(
    snakemake.input.model,
    heave_amplitude=p["heave_m"],
    pitch_amplitude=p["pitch_deg"],
    duration=p["duration_s"],
    dt=p["dt"],
)
prov = {
    **snakemake.params.provenance,
    **surrogate_engine_attrs(snakemake.input.model),
}
write_dataset(ds, snakemake.output.decay, provenance=prov)
