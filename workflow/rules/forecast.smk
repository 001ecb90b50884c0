# Forecast stage (issue #14; README "Wave forecast"): the upstream probe of every test, the
# linear DSWP of the hull elevation issued at every detector update, and the figure of its
# normalised RMS error vs horizon. The fssc schemes with forecast: dswp read
# results/forecast/{test}.nc (detection and GA stages). Water depth: the model's water_depth.


localrules:
    forecast_figure,
    forecast,


rule probe_record:
    input:
        unpack(lambda w: fw.probe_record_inputs(config, w.test)),
        model="results/model/surrogate.nc",
    output:
        probe="results/waves/probes/{test}.nc",
    log:
        "logs/forecast/probe_record/{test}.log",
    priority: 5
    params:
        spec=lambda w: config["tests"][w.test],
        sea_states=config["sea_states"],
        synthesis=SYNTHESIS,
        probe=FORECAST["probe"],
        provenance=lambda w: prov(
            f"tests.{w.test}",
            "sea_states",
            *SYNTHESIS_KEYS,
            "forecast.probe",
        ),
    script:
        "../../scripts/forecast_probe.py"


rule forecast_record:
    input:
        train="results/waves/test_{test}.nc",
        probe="results/waves/probes/{test}.nc",
    output:
        forecast="results/forecast/{test}.nc",
    log:
        "logs/forecast/forecast_record/{test}.log",
    priority: 5
    params:
        spec=lambda w: config["tests"][w.test],
        sea_states=config["sea_states"],
        synthesis=SYNTHESIS,
        settings=FORECAST,
        update_interval_s=config["detection"]["update_interval_s"],
        provenance=lambda w: prov(
            f"tests.{w.test}",
            "sea_states",
            *SYNTHESIS_KEYS,
            "forecast.predictor",
            "forecast.horizon_s",
            "forecast.probe.dt",
            "detection.update_interval_s",
        ),
    script:
        "../../scripts/forecast_record.py"


rule forecast_figure:
    input:
        forecasts=expand("results/forecast/{test}.nc", test=TESTS),
    output:
        figure=report(
            "results/figures/forecast_error.png",
            caption="../report/forecast_error.rst",
            category="Forecast",
        ),
    log:
        "logs/forecast/forecast_figure.log",
    script:
        "../../scripts/forecast_figure.py"


rule forecast:
    input:
        expand("results/waves/probes/{test}.nc", test=TESTS),
        expand("results/forecast/{test}.nc", test=TESTS),
        rules.forecast_figure.output,


# What the forecast is worth (opt-in: `snakemake forecast_value --configfile
# config/forecast_value.yaml`): the weighted FSSC/CSSC ratio of Table 7 over the sweep
# sweeps.forecast_value (probe distance x fixed P3, sweeps.smk), perfect and dswp forecasts.
if config["sweeps"].get("forecast_value", {}).get("active"):

    localrules:
        forecast_value,

    rule forecast_value:
        input:
            sweep="results/sweeps/forecast_value.nc",
        output:
            csv=report(
                "results/tables/forecast_value.csv",
                caption="../report/forecast_value.rst",
                category="Forecast",
            ),
            md="results/tables/forecast_value.md",
            provenance="results/tables/forecast_value.provenance.yaml",
            figure=report(
                "results/figures/forecast_value.png",
                caption="../report/forecast_value.rst",
                category="Forecast",
            ),
        log:
            "logs/forecast/forecast_value.log",
        script:
            "../../scripts/forecast_value.py"
