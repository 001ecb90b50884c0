# Report and archive (DESIGN section 2.9). `snakemake --report results/report.html` collects
# every output a rule marks with report(..., caption="../report/<name>.rst", category=...);
# the `archive` target bundles the outputs of `rule all` with the resolved config, a
# provenance file and a SHA-256 manifest (fowtwin.archive; check with `fowtwin verify`).


report: "../report/workflow.rst"


rule archive:
    input:
        files=lambda w: sorted(set(rules.all.input)),
    output:
        archive=f"results/archive/{fw.archive_name(config['study'], config)}",
    log:
        "logs/report/archive.log",
    params:
        config=config,
        repo=workflow.basedir,
    script:
        "../../scripts/archive.py"
