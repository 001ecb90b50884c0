"""Snakemake script: the damping lookup table (Table 4) and fig 8 from the lookup GA results."""

from fowtwin.io import read_dataset, write_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.lookup import build_lookup
from fowtwin.plots import save_figure
from fowtwin.plots.lookup import fig08_wave_region
from fowtwin.workflow import inherit_engine

script_logger(snakemake.log[0])
p, o = snakemake.params, snakemake.output
best = {
    s: read_dataset(f) for s, f in zip(p.sea_states, snakemake.input.best, strict=True)
}
trains = {
    s: read_dataset(f)
    for s, f in zip(p.sea_states, snakemake.input.trains, strict=True)
}
table = build_lookup(best, trains, mass=p.mass)
prov = inherit_engine(p.provenance, *(b.attrs for b in best.values()))
write_dataset(table, o.lookup, provenance=prov)
write_table(table.to_dataframe().reset_index(), o.zeta, provenance=prov)
save_figure(fig08_wave_region(trains, n_waves=p.n_waves, ramp_s=p.ramp_s), o.figure)
