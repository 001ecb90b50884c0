# Snakemake profile for a laptop or workstation: `snakemake --profile workflow/profiles/local`.
# Every value can be overridden on the command line (e.g. `--cores 2`).
cores: all                   # use every core; rules are single-threaded unless they say so
rerun-incomplete: true       # jobs killed mid-way are rerun (outputs are written atomically)
rerun-triggers: [mtime, params, input, code]
show-failed-logs: true       # print the log of a failed job
keep-going: false            # stop at the first failed job
printshellcmds: false
default-resources:
  mem_mb: 2000               # per job; used only for `--resources mem_mb=...` limits
  runtime: 60                # [min]; informational locally
