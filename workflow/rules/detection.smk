# Sea-state detection stage (paper: "SS detection scheme and optimization", eqs 3-7,
# Tables 2-3, figs 5-6): GA-tuned CSSC/FSSC detectors per test (problems
# detection_{scheme}_{test} of GA_PROBLEMS, run by ga.smk), PSSC with the CSSC's P1, Table 3,
# fig 6 and one GA convergence figure per problem.


localrules:
    detection_outputs,
    detection,


# Every detector on one test: PSSC reuses the CSSC's P1; the dswp schemes read the test's
# forecast record (forecast.smk).
rule detect_sea_state:
    input:
        train="results/waves/test_{test}.nc",
        forecast=lambda w: (
            [f"results/forecast/{w.test}.nc"] if w.test in DSWP_TESTS else []
        ),
        best=expand(
            "results/ga/detection_{scheme}_{{test}}/best.nc",
            scheme=GA_SCHEMES,
        ),
    output:
        detections=expand(
            "results/detection/{scheme}_{{test}}.nc",
            scheme=DETECTION_SCHEMES,
        ),
    log:
        "logs/detection/detect_sea_state/{test}.log",
    priority: 5
    params:
        schemes=DETECTION_SCHEMES,
        ga_schemes=GA_SCHEMES,
        specs=SCHEME_SPECS,
        update_interval_s=config["detection"]["update_interval_s"],
        min_waves=config["detection"]["min_waves"],
        provenance=prov(
            "detection.update_interval_s",
            "detection.min_waves",
            "detection.future_window_s",
            values={"schemes": SCHEME_SPECS},
        ),
    script:
        "../../scripts/detection_run.py"


# Table 3 and fig 6 in one (local) job.
rule detection_outputs:
    input:
        detections=expand(
            "results/detection/{scheme}_{test}.nc",
            scheme=DETECTION_SCHEMES,
            test=TESTS,
        ),
    output:
        csv=report(
            "results/tables/table3_detection.csv",
            caption="../report/table3.rst",
            category="Detection",
        ),
        md="results/tables/table3_detection.md",
        figure=report(
            "results/figures/fig06_estimated_period.png",
            caption="../report/fig06.rst",
            category="Detection",
        ),
    log:
        "logs/detection/detection_outputs.log",
    params:
        schemes=DETECTION_SCHEMES,
        figure_detections=expand(
            "results/detection/{scheme}_{test}.nc",
            scheme=DETECTION_SCHEMES,
            test=FIG_TEST,
        ),
    script:
        "../../scripts/detection_outputs.py"


rule detection:
    input:
        rules.detection_outputs.output,
        expand(
            "results/figures/ga_detection_{scheme}_{test}.png",
            scheme=GA_SCHEMES,
            test=TESTS,
        ),
