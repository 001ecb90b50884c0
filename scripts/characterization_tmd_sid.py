"""Snakemake script: TMD pink-noise system identification -> tmd_sid.nc and Table 5."""

from fowtwin.characterization import calibration_table, tmd_system_identification
from fowtwin.io import write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.workflow import surrogate_engine_attrs

script_logger(snakemake.log[0])
p = dict(snakemake.params.sid)
p["band"] = tuple(p.pop("band_hz"))
p.update(
    periods=p.pop("periods_s"),
    duration=p.pop("duration_s"),
    force_rms=p.pop("force_rms_N"),
)
sid = tmd_system_identification(snakemake.input.model, **p)
o = snakemake.output
prov = {
    **snakemake.params.provenance,
    **surrogate_engine_attrs(snakemake.input.model),
}
write_dataset(sid, o.sid, provenance=prov)
write_table(calibration_table(sid), o.csv, md_path=o.md, provenance=prov)
