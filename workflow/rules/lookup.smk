# Lookup stage (paper: "Damping Coefficient Lookup Table Interpolation", eqs 8-9, Table 4,
# fig 8): one GA per sea-state block over zeta (problems lookup_{sea_state} of GA_PROBLEMS,
# run by ga.smk), on the region around the block's H_max, with the simplified engine, at the
# stiffness the schedules command (schedule.calibration) and with the stroke penalty.


localrules:
    lookup,


# The lookup table (Table 4) and fig 8 (the wave region of every block train) in one job.
rule lookup_table:
    input:
        **fw.calibration_inputs(config),
        best=expand("results/ga/lookup_{sea_state}/best.nc", sea_state=SEA_STATES),
        trains=[fw.lookup_train(config, ss) for ss in SEA_STATES],
        checkpoints=[
            p for ss in SEA_STATES for p in fw.lookup_checkpoints(GA_PROBLEMS, ss)
        ],
    output:
        lookup="results/lookup/lookup.nc",
        zeta=report(
            "results/lookup/zeta.csv",
            caption="../report/table4.rst",
            category="Lookup and schedules",
        ),
        provenance="results/lookup/zeta.provenance.yaml",
        figure=report(
            "results/figures/fig08_wave_region.png",
            caption="../report/fig08.rst",
            category="Lookup and schedules",
        ),
        landscape=report(
            "results/figures/lookup_landscape.png",
            caption="../report/lookup_landscape.rst",
            category="Lookup and schedules",
        ),
    log:
        "logs/lookup/lookup_table.log",
    priority: 5
    params:
        sea_states=SEA_STATES,
        mass=config["tmd"]["mass"],
        n_waves=config["lookup"]["n_waves"],
        ramp_s=config["lookup"]["ramp_s"],
        n_checkpoints=[len(fw.lookup_checkpoints(GA_PROBLEMS, ss)) for ss in SEA_STATES],
        provenance=prov(
            "tmd.mass",
            "lookup.seed",
            "lookup.n_waves",
            "lookup.ramp_s",
            "schedule.calibration",
            engine=ENGINE,
        ),
    script:
        "../../scripts/lookup_table.py"


rule lookup:
    input:
        rules.lookup_table.output,
        expand("results/figures/ga_lookup_{sea_state}.png", sea_state=SEA_STATES),
