# Tiny configuration for the CI smoke run (merged over config/config.yaml by
# `snakemake --configfile config/test.yaml`): short records, two seeds, small GAs.
waves:
  dt: 0.5
  n_components: 120
  seeds: [1, 2]
  durations: {1h: 600, 3h: 1200}
  welch_segment_s: 200
  convergence_step_s: 200
tests:
  gradual:
    sequence: [SS1, SS2, SS3, SS4]
    block_s: 300
    ramp_s: 30
    seed: 11
  storm:
    sequence: [SS1, SS4]
    block_s: [400, 300]
    ramp_s: 30
    seed: 12
detection:                   # tiny GAs: 8 individuals, 3 generations, checkpoints 0, 2, 3
  schemes:
    cssc: {generations: 3, genes: {P1: [100, 3600], P2: [0, 1]}}
    fssc: {generations: 3, genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
  ga: {population: 8, gens_per_step: 2}
