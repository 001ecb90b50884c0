# fowtwin study configuration: the reference study's values (Table 1 and the text).
# Every key is described, with its unit and bounds, in config/schema.yaml; see config/README.md.

study: iea15-volturnus-tmd   # short name of the study, used in archive names

# --- Wave synthesis (paper: "Wave Frequency Spectrum Generation", eq. 1) -------------------
waves:
  dt: 0.1                    # sample step of every wave train [s]
  n_components: 500          # d: random frequencies drawn between the cut-offs (eq. 1)
  alpha: 320.0               # JONSWAP alpha of eq. 1 before scaling to the target Hs [-]
  cutoff: table              # cut-offs: 'table' (Table 1) or 'rule' (energy < fraction of peak)
  cutoff_fraction: 0.001     # the 0.1 %-of-peak rule used when cutoff = rule [-]
  apply_c_cal: false         # multiply train amplitudes by C_cal (basin paddle command) [-]
  seeds: [1, 2, 3, 4, 5]     # wave seeds of the SS-block trains (fig 1 uses 5 seeds)
  durations: {1h: 3600, 3h: 10800}   # lengths of the SS-block trains [s]; 3h is the reference
  spectrum_df: 0.0005        # frequency step of the tabulated spectra in spectra.nc [Hz]
  welch_segment_s: 600       # Welch segment length for spectral estimates of records [s]
  convergence_step_s: 300    # step of the leading-record lengths t in e(t) (eq. 2) [s]

# --- Sea-state building blocks (Table 1) --------------------------------------------------
sea_states:
  SS1: {Hs: 3.1, Tp: 8.96, gamma: 1.8, f_low: 0.0599, f_high: 0.3540, c_cal: 1.1856}
  SS2: {Hs: 6.3, Tp: 11.46, gamma: 2.75, f_low: 0.0514, f_high: 0.2752, c_cal: 1.0580}
  SS3: {Hs: 8.1, Tp: 12.8, gamma: 2.75, f_low: 0.0455, f_high: 0.2531, c_cal: 1.0397}
  SS4: {Hs: 10.9, Tp: 14.2, gamma: 2.75, f_low: 0.0411, f_high: 0.2557, c_cal: 1.0209}

# --- Sea-state-varying tests ("SS-Varying Test Description", fig 4) ------------------------
tests:
  gradual:                   # test 1: gradual increase of extremity, 1 h per block
    sequence: [SS1, SS2, SS3, SS4]
    block_s: 3600            # block length [s] (one number or one per block)
    ramp_s: 30               # h: linear N1/N2 ramp between blocks [s]
    seed: 11                 # wave seed of the test's blocks
  storm:                     # test 2: calm condition, then a sudden storm (our design)
    sequence: [SS1, SS4]
    block_s: [7200, 3600]    # 2 h calm, then 1 h storm [s]
    ramp_s: 30               # ramp between calm and storm [s]
    seed: 12

# --- Simulation engine (DESIGN section 3) --------------------------------------------------
engine:
  name: surrogate            # surrogate | openfast | auto
  deck_dir: null             # base deck folder; null = rosco's IEA-15-240-RWT-UMaineSemi deck
  surrogate:                 # built-in surrogate (results/model/surrogate.nc from the deck)
    radiation_dt: 0.2        # sample step of the radiation IRF for the ERA fit [s]
    radiation_tmax: 60       # length of the sampled radiation IRF [s]
    heave_states: 8          # radiation-memory states of heave [-]
    surge_pitch_states: 20   # radiation-memory states of the coupled surge-pitch block [-]
    mooring_dynamics: moordyn    # line inertia + damping from MoorDyn forced motion | none
    mooring_amplitudes: [2.0, 1.0, 1.5]  # identification amplitudes: surge m, heave m, pitch deg
    mooring_cycles: 2        # analysed cycles per identification run [-]
    tower_flexibility: quasi_static   # ElastoDyn tower FA mode 1 condensed (Guyan) | rigid
    mooring_waves:           # in-wave line damping: surge/pitch identification repeated with
      Hs: 8.1                #   the wave-frequency motion of this sea superposed [m]
      Tp: 12.8               #   [s]
      gamma: 2.75            #   [-]
      cycles: 4              #   analysed cycles per in-wave run [-]
      seed: 0                #   phase seed of the reference sea [-]
  openfast:                  # OpenFAST engine (used when name is openfast, or auto finds one)
    executable: null         # path or command; null = $FOWTWIN_OPENFAST, else `openfast` on PATH
    timeout_s: 7200          # wall-clock limit of one run [s]; the run is killed after it
    retries: 1               # Snakemake retries of a failed run job
    full: {dt: 0.025}        # 'full' fidelity: the deck's DOFs, glue step DT [s]
    simplified: {dt: 0.05}   # 'simplified': larger DT [s], fewer outputs and DOFs (paper)
    second_order: true       # HydroDyn second-order difference-frequency loads (full QTF)
    wind: false              # false = waves only (basin test); true = deck's 15 m/s + AeroDyn
    output_format: binary    # binary (float64 .outb) | compressed (16-bit .outb) | text (.out)
    wave_low_cutoff: 0.0     # SeaState WvLowCOff on the supplied elevation [rad/s]
    wave_high_cutoff: null   # SeaState WvHiCOff [rad/s]; null = Nyquist pi/WaveDT
    keep_outputs: true       # false: keep only log, summary and harvested result per case
    max_mean_heave_m: 5.0    # reject a run whose mean heave exceeds this magnitude [m]

# --- Hull TMDs ------------------------------------------------------------------------------
tmd:
  mass: 686000.0             # m of each of the three TMDs [kg] (eq. 8)
  stc_files: null            # StC files with TMD positions; null = deck's StC-Force-Col1..3.dat
  stroke_limit_m: null       # end stops at +-L [m]; null = the StC template's stops (10 m, column keel)
  stop_stiffness: 1.0e+7     # OpenFAST end-stop spring StC_Z_KS [N m-1]
  stop_damping: 1.0e+6       # OpenFAST end-stop damper StC_Z_CS, moving into a stop [N s m-1]

# --- Characterization tests ("Characterization tests", "TMD set-point characterization") ----
characterization:
  offset: {max_m: 20.0, n: 41}   # quasi-static surge offsets -max_m..+max_m [m], n points
  free_decay:                # TMDs locked, AddBQuad drag kept quadratic (fig 13)
    heave_m: 2.0             # initial heave offset [m]
    pitch_deg: 3.0           # initial pitch offset [deg]
    duration_s: 600          # length of each decay [s]
    dt: 0.02                 # RK4 step [s]
  tmd_sid:                   # pink-noise force on each TMD, FFT fit, f0 = a k^b (eq. 10)
    periods_s: [6, 8, 10, 12, 15, 20, 25, 30]   # set-point periods, K = (2 pi/T)^2 m [s]
    zeta: 0.05               # set-point damping ratio, C = 2 zeta sqrt(K m) [-]
    duration_s: 1800         # one period of the periodic pink noise [s]
    repeats: 3               # periods applied from rest; the last is analysed
    dt: 0.05                 # time step [s]
    force_rms_N: 50000.0     # std of the noise force [N]
    band_hz: [0.01, 1.0]     # noise band [Hz]
    hull: free               # free: TMD in the floating hull; fixed: on a fixed base
    fit_mass: true           # fit the effective moving mass as well
    seed: 0                  # noise seed

# --- Sea-state detection ("SS detection scheme and optimization", eqs 3-7, Tables 2-3) -----
detection:
  update_interval_s: 30      # detector update step = evaluation instants of eq. 7 [s]
  min_waves: 3               # a window with fewer waves holds the previous estimate [-]
  future_window_s: null      # P3 of every FSSC scheme fixed [s]; null = tuned by the GA (genes.P3)
  schemes:                   # GA problems detection_{scheme}_{test}; bounds = Table 2
    cssc:
      detector: cssc
      generations: 40        # paper: 40 for CSSC
      genes: {P1: [100, 3600], P2: [0, 1]}        # P1 = past window [s], P2 = weight shape [-]
    fssc:                    # FSSC-perfect: future waves = the designed train (paper's assumption)
      detector: fssc
      forecast: designed
      generations: 60        # paper: 60 for FSSC (more genes)
      genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}  # P3 [s], P4 [-]
    fssc_dswp:               # FSSC-dswp: future waves from the probe's linear DSWP (forecast:)
      detector: fssc
      forecast: dswp
      generations: 60
      genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}
  ga:                        # fowtwin.ga settings (schema $defs/ga_settings)
    mode: batch              # batch (vectorised populations) | scatter (one job per individual)
    population: 60           # paper: 60 individuals
    gens_per_step: 60        # generations per job/checkpoint (result does not depend on it;
                             # with the surrogate one step holds a whole GA: fewer, longer jobs)
    seed: 1                  # with the problem name, seeds Python's random and NumPy
    hall_of_fame: 5          # best distinct individuals kept
    elite: 1                 # best individual survives every generation
    tournament_size: 3       # DEAP selTournament
    crossover: sbx           # DEAP cxSimulatedBinaryBounded (or blend)
    crossover_probability: 0.9
    crossover_eta: 15.0      # SBX crowding degree [-]
    mutation: polynomial     # DEAP mutPolynomialBounded
    mutation_probability: 0.3
    mutation_eta: 20.0       # polynomial-mutation crowding degree [-]
    gene_mutation_probability: null   # per-gene mutation probability; null = 1/n_genes

# --- Wave forecast for the FSSC-dswp (fowtwin.forecast; README "Wave forecast") -----------
forecast:
  probe:                     # results/waves/probes/{test}.nc
    distance_m: 2200.0       # L: probe upstream of the hull along the wave heading [m]
    dt: 0.1                  # probe sample step [s]
    noise_fraction: 0.0      # white measurement noise, std as a fraction of Hs(t) [-]
    seed: 1                  # noise seed (with the test's seed)
    records: {}              # test -> measured probe netCDF (probe_elevation on time) instead
  predictor:                 # linear DSWP (fowtwin.forecast.LinearWavePredictor)
    window_s: null           # T: fitted probe window [s]; null = L / c_g,min (zone from the nowcast)
    regularisation: 0.001    # ridge lambda relative to the mean diagonal of A^T A [-]
    energy_fraction: 0.995   # share of the variance in the significant band (the zone) [-]
    fallback: nan            # outside the predictable zone: nan | zero (flagged either way)
  horizon_s: 200.0           # longest horizon of results/forecast/{test}.nc [s]; >= P3 bounds

# --- Damping lookup table ("Damping Coefficient Lookup Table Interpolation", Table 4) --------
lookup:
  seed: 1                    # wave seed of the 1 h block trains used (one of waves.seeds)
  n_waves: 40                # x_w: waves analysed around H_max (same count for every block)
  ramp_s: 200                # T_ramp: ramp-in simulated before them [s]
  fidelity: simplified       # the study's simplified model
  dt: 0.1                    # engine step of the lookup runs [s]
  zeta_bounds: [0.0, 1.0]    # zeta in [0, 1]: the study's policy (underdamped TMDs, eq. 9)
  stroke_exceedance: 0.001   # allowed P(|stroke| > tmd.stroke_limit_m); beyond: fitness x P/0.001
  weights: {PtfmPitch: 1.0}  # fitness: std of pitch after the ramp
  generations: 15            # GA generations per sea state (one gene)
  ga:
    mode: batch              # batch needs the surrogate; with OpenFAST set scatter (checked)
    population: 20           # one gene: a small population suffices
    gens_per_step: 15
    seed: 3

# --- K/C schedules (fig 9, Table 5) ----------------------------------------------------------
schedule:
  controllers: [locked, passive, pssc, cssc, fssc, fssc_dswp]  # simulated for every test
  # locked = TMDs locked, only their mass acts (the study's "fixed" case, every ratio's baseline)
  passive_sea_state: SS2     # the passive TMDs keep SS2's lookup tuning (design sea state)
  calibration: characterization     # f0 = a k^b from the TMD system identification (Table 5)

# --- Full simulations -----------------------------------------------------------------------
runs:
  fidelity: full
  dt: 0.05                   # engine step [s]
  jobs: test                 # test: a test's runs in one job (surrogate) | case: one job per
                             #   run (OpenFAST, SLURM; checked against the engine)

# --- Validation of the surrogate against OpenFAST (issue #12) -----------------------------
validation:
  reference: committed       # committed: tests/data/validation runs | openfast: run them here
  seed: 21                   # wave seed of the reference sea states [-]
  lead_in_s: 400             # simulated from rest before the analysed record [s]
  duration_s: 1800           # analysed record (the 28 s pitch resonance needs >= 30 min) [s]
  dt: 0.1                    # output step of the reference runs [s]
  sea_states: [SS1, SS2, SS3, SS4]
  zeta: {light: 0.1, heavy: 0.8}   # TMD damping ratios (eq. 9), K tuned to each Tp (eq. 8)
  tuning_period_factor: 1.0  # TMD tuning period = this x Tp [-]
  scheduled:                 # one scheduled K/C case: K/C steps every window_s
    sea_state: SS3
    periods_s: [10.0, 12.8, 16.0, 28.0]
    zeta: [0.1, 0.8, 0.3, 0.1]
    window_s: 550
  decay: {duration_s: 800}   # locked free decay in still water from the deck's initial pose
  simplified: SS2            # fig 7: simplified vs full OpenFAST in this sea (light damping)
  lf_cutoff_hz: 0.05         # low-frequency band: below this [Hz]
  wave_band_hz: [0.05, 0.25] # wave band [Hz]

# --- Post-processing (figs 14-18, Table 7) --------------------------------------------------
postpro:
  dofs: [PtfmHeave, PtfmPitch, TwrBsMyt]
  threshold: 0.05            # RAO input filter: 5 % of the wave PSD peak
  bin_width_hz: 0.005        # frequency-bin width of dA [Hz]
  segment_s: 600             # Welch segment of response spectra [s]
  skip_s: 200                # start-up transient left out [s]
  steepness_window: 50       # moving average over 50 waves (fig 17)

# --- Parameter sweeps (DESIGN section 6; README "HPC, sweeps, report and archive") ---------
sweeps:
  tmd_ramp:                  # example: TMD mass x ramp length h of test 1 on the FSSC runs
    active: false            # true: `snakemake sweeps` (and `all`) build it
    combine: grid            # grid = every combination; zip = the i-th values together
    parameters:              # name -> config key set at each point, its values, units
      tmd_mass: {key: tmd.mass, values: [500000.0, 686000.0, 850000.0], units: kg}
      ramp_s: {key: tests.gradual.ramp_s, values: [15, 30, 60], units: s}
    aggregate:               # each point's file merged into results/sweeps/tmd_ramp.nc
      file: runs/fssc_gradual.nc
      variables: [PtfmPitch, PtfmHeave]
      statistic: std         # per-point summary in the figure: std | mean | max | min | rms
  forecast_value:            # what the forecast is worth: FSSC/CSSC vs P3 and probe distance (6 points)
    active: false            # opt-in: snakemake forecast_value --configfile config/forecast_value.yaml
    combine: grid
    parameters:
      distance_m: {key: forecast.probe.distance_m, values: [1000.0, 2200.0, 3300.0], units: m}
      P3: {key: detection.future_window_s, values: [40.0, 120.0], units: s}
    aggregate:               # Table 7 cells of every comparison of test 1
      file: postpro/responses_gradual.nc
      variables: [weighted_ratio]
      statistic: mean
