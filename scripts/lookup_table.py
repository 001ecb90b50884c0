"""Snakemake script: the damping lookup table (Table 4, with the GA's fitness landscape),
fig 8 and the landscape figure from the lookup GA results."""

from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.lookup import build_lookup, table4
from fowtwin.plots import save_figure
from fowtwin.plots.lookup import fig08_wave_region, lookup_landscape
from fowtwin.schedule import read_calibration
from fowtwin.tmd import ideal_calibration
from fowtwin.workflow import inherit_engine

script_logger(snakemake.log[0])
i, p, o = snakemake.input, snakemake.params, snakemake.output
best = {s: read_dataset(f) for s, f in zip(p.sea_states, i.best, strict=True)}
trains = {s: read_dataset(f) for s, f in zip(p.sea_states, i.trains, strict=True)}
files = iter(i.checkpoints)
chains = {
    s: [read_dataset(next(files)) for _ in range(n)]
    for s, n in zip(p.sea_states, p.n_checkpoints, strict=True)
}
cal = (
    read_calibration(i.calibration)
    if "calibration" in i.keys()
    else ideal_calibration(p.mass)
)
table = build_lookup(best, trains, mass=p.mass, calibration=cal, checkpoints=chains)
prov = inherit_engine(p.provenance, *(b.attrs for b in best.values()))
write_dataset(table, o.lookup, provenance=prov)
write_table(table4(table), o.zeta, provenance=prov)
save_figure(fig08_wave_region(trains, n_waves=p.n_waves, ramp_s=p.ramp_s), o.figure)
save_figure(lookup_landscape(table), o.landscape)
