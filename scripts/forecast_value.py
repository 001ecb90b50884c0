"""Snakemake script: what the forecast is worth (value-of-forecast sweep), table and figure."""

from fowtwin.forecast.value import forecast_value_table
from fowtwin.io import read_dataset, write_table
from fowtwin.logs import script_logger
from fowtwin.plots import save_figure
from fowtwin.plots.forecast import fig_forecast_value
from fowtwin.workflow import provenance_of

script_logger(snakemake.log[0])
o = snakemake.output
sweep = read_dataset(snakemake.input.sweep, required=["weighted_ratio"])
table = forecast_value_table(sweep)
write_table(
    table,
    o.csv,
    md_path=o.md,
    float_format="%.4f",
    provenance=provenance_of(sweep.attrs),
)
save_figure(fig_forecast_value(table), o.figure)
