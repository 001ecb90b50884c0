# Snakemake profile for a SLURM cluster: `snakemake --profile workflow/profiles/slurm`.
# Needs the executor plugin: `pip install -e ".[hpc]"` (snakemake-executor-plugin-slurm 2.8.0).
# Run it from a login node inside tmux/screen (Snakemake submits, watches and resubmits jobs).
# EDIT for your site: slurm_account and slurm_partition below (or pass
# `--default-resources slurm_account=... slurm_partition=...`, which replaces this block).
executor: slurm
jobs: 200                    # jobs queued or running at once
latency-wait: 120            # shared file systems can show a job's outputs late [s]
rerun-incomplete: true       # resume: jobs that died mid-way are rerun
rerun-triggers: [mtime, params, input, code]
keep-going: true             # one failed job does not stop independent ones
show-failed-logs: true
retries: 0                   # engine rules carry their own `retries:` (engine.openfast.retries)
max-status-checks-per-second: 1
# Status queries: 'sacct' (plugin default when installed) needs the accounting database; on a
# cluster without one add `--slurm-status-command squeue` (needs MinJobAge >= 3 x
# --slurm-init-seconds-before-status-checks), else Snakemake waits forever.
slurm-logdir: logs/slurm     # sbatch logs of every job, kept under the workflow's logs/
slurm-keep-successful-logs: true
groups:                      # small jobs that follow each other run as one Slurm job
  - sweep_aggregate=sweep_summary
  - sweep_figure=sweep_summary
default-resources:
  # slurm_account: "my_project"   # EDIT: your SLURM account (else the plugin guesses one)
  # slurm_partition: "compute"    # EDIT: your partition (else the cluster default)
  runtime: 30                # [min] wall clock of post-processing and small jobs
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  # OpenFAST or surrogate simulation of one case (runs.smk). OpenFAST on one core takes about
  # real time x 0.5-2 for the full model; a 3 h test case fits in engine.openfast.timeout_s
  # (7200 s by default) plus deck writing and harvesting.
  simulate_case:
    runtime: 180
    mem_mb: 4000
    cpus_per_task: 1
  # One GA checkpoint step (gens_per_step generations) with the surrogate, or one generation
  # whose individuals are evaluated in this job.
  ga_step:
    runtime: 120
    mem_mb: 4000
    cpus_per_task: 1
  # GA with mode: scatter: one engine evaluation of one individual per job (fan-out).
  ga_evaluate_individual:
    runtime: 120
    mem_mb: 4000
    cpus_per_task: 1
  ga_ask:
    runtime: 10
    mem_mb: 1000
  build_surrogate:
    runtime: 30
    mem_mb: 4000
  duration_convergence:
    runtime: 30
    mem_mb: 4000
  postpro_responses:
    runtime: 30
    mem_mb: 4000
  sweep_aggregate:
    runtime: 30
    mem_mb: 8000
