"""Snakemake script: TMD pink-noise system identification -> tmd_sid.nc and Table 5."""

from fowtwin.characterization import calibration_table, tmd_system_identification
from fowtwin.io import write_dataset, write_table
from fowtwin.logs import script_logger

script_logger(snakemake.log[0])
p = dict(snakemake.params.sid)
p["band"] = tuple(p.pop("band_hz"))
p.update(
    periods=p.pop("periods_s"),
    duration=p.pop("duration_s"),
    force_rms=p.pop("force_rms_N"),
)
sid = tmd_system_identification(snakemake.input.model, **p)
write_dataset(sid, snakemake.output.sid, provenance=snakemake.params.provenance)
write_table(calibration_table(sid), snakemake.output.csv, md_path=snakemake.output.md)
