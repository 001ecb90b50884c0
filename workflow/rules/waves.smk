# Wave stage (paper: Table 1, eqs 1-2, figs 1-4): spectra, block trains per seed, duration
# convergence, sea-state-varying test trains.


localrules:
    wave_figures,
    waves,


rule spectra:
    output:
        spectra="results/waves/spectra.nc",
    log:
        "logs/waves/spectra.log",
    params:
        sea_states=config["sea_states"],
        spectrum={
            "df": config["waves"]["spectrum_df"],
            "alpha": config["waves"]["alpha"],
            "cutoff_fraction": config["waves"]["cutoff_fraction"],
        },
        provenance=prov(
            "sea_states", "waves.spectrum_df", "waves.alpha", "waves.cutoff_fraction"
        ),
    script:
        "../../scripts/waves_spectra.py"


# The trains of every sea-state block for one seed, one file per block and duration. The job
# of a seed does not depend on the other seeds, so adding a seed leaves the others in place.
rule synthesize_wave_train:
    output:
        trains=expand(
            "results/waves/trains/{sea_state}_seed{{seed}}_{duration}.nc",
            sea_state=SEA_STATES,
            duration=config["waves"]["durations"],
        ),
    log:
        "logs/waves/synthesize_wave_train/seed{seed}.log",
    priority: 5
    params:
        sea_states=config["sea_states"],
        durations=config["waves"]["durations"],
        synthesis=SYNTHESIS,
        provenance=prov("sea_states", "waves.durations", *SYNTHESIS_KEYS),
    script:
        "../../scripts/waves_train.py"


rule duration_convergence:
    input:
        spectra="results/waves/spectra.nc",
        trains=list(fw.reference_trains(config).values()),
    output:
        convergence="results/waves/duration_convergence.nc",
    log:
        "logs/waves/duration_convergence.log",
    params:
        train_keys=list(fw.reference_trains(config)),
        convergence={
            "dt": config["waves"]["dt"],
            "short_s": config["waves"]["durations"]["1h"],
            "segment_s": config["waves"]["welch_segment_s"],
            "lengths_s": [
                config["waves"]["convergence_step_s"] * (i + 1)
                for i in range(
                    int(
                        config["waves"]["durations"]["3h"]
                        // config["waves"]["convergence_step_s"]
                    )
                )
            ],
        },
        provenance=prov(
            "sea_states",
            "waves.seeds",
            "waves.dt",
            "waves.durations",
            "waves.welch_segment_s",
            "waves.convergence_step_s",
        ),
    script:
        "../../scripts/waves_convergence.py"


rule test_train:
    output:
        test="results/waves/test_{test}.nc",
    log:
        "logs/waves/test_train/{test}.log",
    priority: 5
    params:
        test=lambda w: config["tests"][w.test],
        sea_states=config["sea_states"],
        synthesis=SYNTHESIS,
        provenance=lambda w: prov(f"tests.{w.test}", "sea_states", *SYNTHESIS_KEYS),
    script:
        "../../scripts/waves_test.py"


rule wave_figures:
    input:
        spectra="results/waves/spectra.nc",
        convergence="results/waves/duration_convergence.nc",
        tests=expand("results/waves/test_{test}.nc", test=TESTS),
    output:
        fig01=report(
            "results/figures/fig01_duration_error.png",
            caption="../report/fig01.rst",
            category="Waves",
        ),
        fig02=report(
            "results/figures/fig02_hs_1h_3h.png",
            caption="../report/fig02.rst",
            category="Waves",
        ),
        fig03=report(
            "results/figures/fig03_tp_1h_3h.png",
            caption="../report/fig03.rst",
            category="Waves",
        ),
        fig04=report(
            "results/figures/fig04_test_design.png",
            caption="../report/fig04.rst",
            category="Waves",
        ),
    log:
        "logs/waves/wave_figures.log",
    params:
        tests=TESTS,
    script:
        "../../scripts/waves_figures.py"


rule waves:
    input:
        rules.spectra.output,
        expand(
            "results/waves/trains/{sea_state}_seed{seed}_{duration}.nc",
            sea_state=SEA_STATES,
            seed=config["waves"]["seeds"],
            duration=config["waves"]["durations"],
        ),
        rules.duration_convergence.output,
        expand("results/waves/test_{test}.nc", test=TESTS),
        rules.wave_figures.output,
