# Parameter sweeps (DESIGN section 6): each active entry of config `sweeps:` is a table of
# values for config keys (snakemake.utils.Paramspace). Every point is a Snakemake module of the
# whole workflow with that point's config, its results under results/sweeps/{name}/{point}/
# and logs under logs/sweeps/{name}/{point}/; its rules are named <module_name(...)><rule>.
# A point runs only the stages its aggregated file needs, and a point whose values did not
# change keeps its files. sweep_aggregate merges the points into results/sweeps/{name}.nc.
# Points have an empty `sweeps:` section, so this file declares nothing inside a point.
from snakemake.utils import Paramspace

SWEEPS = {}
for _sweep, _spec in config["sweeps"].items():
    if not _spec["active"]:
        continue
    _space = Paramspace(fw.sweep_points(_spec), filename_params="*")
    SWEEPS[_sweep] = {
        "spec": _spec,
        "points": list(_space.instance_patterns),
        "values": _space.dataframe.to_dict("records"),
    }
    for _point, _values in zip(SWEEPS[_sweep]["points"], SWEEPS[_sweep]["values"]):
        _module = fw.module_name(_sweep, _point)
        _prefixes = {
            "results/": f"results/sweeps/{_sweep}/{_point}/",
            "logs/": f"logs/sweeps/{_sweep}/{_point}/",
        }

        module:
            name: _module
            snakefile:
                "../../Snakefile"
            config:
                fw.point_config(config, _spec, _values)
            replace_prefix:
                _prefixes

        use rule * from _module exclude all as _module*


localrules:
    sweep_figure,
    sweeps,


rule sweep_aggregate:
    input:
        points=lambda w: [
            f"results/sweeps/{w.name}/{p}/{SWEEPS[w.name]['spec']['aggregate']['file']}"
            for p in SWEEPS[w.name]["points"]
        ],
    output:
        dataset="results/sweeps/{name}.nc",
    log:
        "logs/sweeps/sweep_aggregate/{name}.log",
    wildcard_constraints:
        name="|".join(SWEEPS) or "(?!)",
    params:
        points=lambda w: SWEEPS[w.name]["points"],
        values=lambda w: SWEEPS[w.name]["values"],
        parameters=lambda w: SWEEPS[w.name]["spec"]["parameters"],
        combine=lambda w: SWEEPS[w.name]["spec"]["combine"],
        aggregate=lambda w: SWEEPS[w.name]["spec"]["aggregate"],
        provenance=lambda w: prov(f"sweeps.{w.name}"),
    script:
        "../../scripts/sweep_aggregate.py"


rule sweep_figure:
    input:
        dataset="results/sweeps/{name}.nc",
    output:
        figure=report(
            "results/figures/sweep_{name}.png",
            caption="../report/sweep.rst",
            category="Sweeps",
            labels={"sweep": "{name}"},
        ),
    log:
        "logs/sweeps/sweep_figure/{name}.log",
    wildcard_constraints:
        name="|".join(SWEEPS) or "(?!)",
    params:
        name=lambda w: w.name,
        aggregate=lambda w: SWEEPS[w.name]["spec"]["aggregate"],
    script:
        "../../scripts/sweep_figure.py"


rule sweeps:
    input:
        expand("results/sweeps/{name}.nc", name=SWEEPS),
        expand("results/figures/sweep_{name}.png", name=SWEEPS),
