# Lookup stage (paper: "Damping Coefficient Lookup Table Interpolation", eqs 8-9, Table 4,
# fig 8): one GA per sea-state block over zeta, on the region around the block's H_max, with
# the simplified engine; the GA chains run through the generic rules ga_step / ga_best.
from fowtwin.lookup import ga_problem as lookup_ga_problem

LOOKUP_SEED = config["lookup"]["seed"]
LOOKUP_TRAIN = f"results/waves/trains/{{sea_state}}_seed{LOOKUP_SEED}_1h.nc"

GA_PROBLEMS.update(
    {
        f"lookup_{ss}": {
            **lookup_ga_problem(
                ss,
                LOOKUP_TRAIN.format(sea_state=ss),
                "results/model/surrogate.nc",
                ga_settings=config["lookup"]["ga"],
                generations=config["lookup"]["generations"],
                n_waves=config["lookup"]["n_waves"],
                ramp_s=config["lookup"]["ramp_s"],
                mass=config["tmd"]["mass"],
                dt=config["lookup"]["dt"],
                fidelity=config["lookup"]["fidelity"],
                weights=config["lookup"]["weights"],
                zeta_bounds=config["lookup"]["zeta_bounds"],
                engine=RUN_ENGINE,
                engine_settings=RUN_OPTIONS,
            ),
            "provenance": prov("lookup", "engine", "tmd", "waves", "sea_states"),
        }
        for ss in config["sea_states"]
    }
)


rule lookup_table:
    input:
        best=expand(
            "results/ga/lookup_{sea_state}/best.nc", sea_state=config["sea_states"]
        ),
        trains=expand(LOOKUP_TRAIN, sea_state=config["sea_states"]),
    output:
        lookup="results/lookup/lookup.nc",
        zeta=report(
            "results/lookup/zeta.csv",
            caption="../report/table4.rst",
            category="Lookup and schedules",
        ),
    log:
        "logs/lookup/lookup_table.log",
    params:
        sea_states=list(config["sea_states"]),
        mass=config["tmd"]["mass"],
        provenance=prov("lookup", "engine", "tmd", "waves", "sea_states"),
    script:
        "../../scripts/lookup_table.py"


rule fig08_wave_region:
    input:
        trains=expand(LOOKUP_TRAIN, sea_state=config["sea_states"]),
    output:
        figure=report(
            "results/figures/fig08_wave_region.png",
            caption="../report/fig08.rst",
            category="Lookup and schedules",
        ),
    log:
        "logs/lookup/fig08_wave_region.log",
    params:
        sea_states=list(config["sea_states"]),
        n_waves=config["lookup"]["n_waves"],
        ramp_s=config["lookup"]["ramp_s"],
    script:
        "../../scripts/lookup_figure.py"


rule lookup:
    input:
        rules.lookup_table.output,
        rules.fig08_wave_region.output,
        expand(
            "results/figures/ga_lookup_{sea_state}.png", sea_state=config["sea_states"]
        ),
