"""Snakemake script: TMD pink-noise system identification -> tmd_sid.nc and Table 5."""

from fowtwin.characterization import (
    SIDSettings,
    calibration_table,
    tmd_system_identification,
)
from fowtwin.io import write_dataset, write_table
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
settings = SIDSettings.from_config(snakemake.params.sid)
sid = tmd_system_identification(snakemake.input.model, settings)
write_dataset(sid, snakemake.output.sid, provenance=snakemake.params.provenance)
write_table(calibration_table(sid), snakemake.output.csv, md_path=snakemake.output.md)
