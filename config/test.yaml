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
validation:                  # its cases differ from the committed references' (tiny waves)
  reference: none
detection:                   # tiny GAs: 8 individuals, 3 generations, checkpoints 0, 2, 3
  schemes:
    cssc: {generations: 3, genes: {P1: [100, 3600], P2: [0, 1]}}
    fssc: {generations: 3, genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
    fssc_dswp: {generations: 3, genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
  ga: {population: 8, gens_per_step: 2}
sweeps:                      # tiny active sweep (CI smoke and Slurm tests): 2 ramps x 2 seeds
  ramp_seed:
    active: true
    parameters:
      ramp_s: {key: tests.gradual.ramp_s, values: [10, 30], units: s}
      seed: {key: tests.gradual.seed, values: [11, 21], units: "1"}
    aggregate: {file: waves/test_gradual.nc, variables: [Wave1Elev, Hs_target]}
forecast:                    # a probe close enough for the 300 s blocks (zone up to ~33 s)
  probe: {distance_m: 600.0, dt: 0.5}
  predictor: {window_s: 300.0}
  horizon_s: 130.0
lookup:
  n_waves: 15
  ramp_s: 60
  generations: 2
  ga: {population: 6, gens_per_step: 2, seed: 3}
postpro:
  segment_s: 100
  skip_s: 50
  steepness_window: 10
characterization:
  offset: {max_m: 10.0, n: 5}
  free_decay: {heave_m: 2.0, pitch_deg: 3.0, duration_s: 200, dt: 0.05}
  tmd_sid: {periods_s: [8, 20], duration_s: 600, repeats: 2, dt: 0.1}
engine:
  surrogate: {mooring_cycles: 1}
