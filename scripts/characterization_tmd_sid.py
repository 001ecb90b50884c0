"""Snakemake script: TMD pink-noise system identification -> tmd_sid.nc and Table 5."""

from fowtwin.characterization import (
    SIDSettings,
    calibration_table,
    tmd_system_identification,
)
from fowtwin.io import write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
settings = SIDSettings.from_config(snakemake.params.sid)
sid = tmd_system_identification(snakemake.input.model, settings)
o = snakemake.output
prov = {
    **snakemake.params.provenance,
    **surrogate_engine_attrs(snakemake.input.model),
}
write_dataset(sid, o.sid, provenance=prov)
write_table(calibration_table(sid), o.csv, md_path=o.md, provenance=prov)
