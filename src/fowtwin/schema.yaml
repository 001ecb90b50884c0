$schema: "https://json-schema.org/draft/2020-12/schema"
title: fowtwin configuration
description: >
  The study configuration. Units are given in brackets in each description. Unknown keys are
  rejected at every level (additionalProperties false). Defaults are filled in by validation.
type: object
additionalProperties: false
required: [sea_states, tests]

$defs:
  seconds_positive:
    type: number
    exclusiveMinimum: 0
  sea_state:
    type: object
    description: a JONSWAP sea-state block (Table 1)
    additionalProperties: false
    required: [Hs, Tp, gamma, f_low, f_high]
    properties:
      Hs:
        type: number
        exclusiveMinimum: 0
        maximum: 30
        description: significant wave height [m], > 0
      Tp:
        type: number
        exclusiveMinimum: 0
        maximum: 40
        description: peak period [s], > 0
      gamma:
        type: number
        minimum: 1
        maximum: 10
        description: JONSWAP peak-enhancement factor [-], 1 (Pierson-Moskowitz) to 10
      f_low:
        type: number
        exclusiveMinimum: 0
        description: lower cut-off frequency [Hz], > 0 and < f_high
      f_high:
        type: number
        exclusiveMinimum: 0
        maximum: 5
        description: upper cut-off frequency [Hz], > f_low and below the Nyquist frequency
      c_cal:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: basin amplitude calibration coefficient [-] (Table 1)
  test:
    type: object
    description: a sea-state-varying test train
    additionalProperties: false
    required: [sequence, block_s]
    properties:
      sequence:
        type: array
        minItems: 1
        items: {type: string, pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
        description: names of the sea-state blocks in order (each a key of sea_states)
      block_s:
        description: block length [s], one number for all blocks or one per block
        oneOf:
          - {type: number, exclusiveMinimum: 0}
          - {type: array, minItems: 1, items: {type: number, exclusiveMinimum: 0}}
      ramp_s:
        type: number
        minimum: 0
        default: 30
        description: h, length of the linear N1/N2 ramp between blocks [s]
      seed:
        type: integer
        minimum: 0
        default: 0
        description: wave seed of the test's blocks [-]

  bounds:
    type: array
    description: "[lower, upper] bounds of a GA gene (lower < upper), in the gene's unit"
    minItems: 2
    maxItems: 2
    items: {type: number}
  ga_settings:
    type: object
    description: genetic-algorithm settings shared by every problem of a stage (fowtwin.ga)
    additionalProperties: false
    default: {}
    properties:
      mode:
        enum: [batch, scatter]
        default: batch
        description: >
          'batch' = one job per gens_per_step generations, each population evaluated in one
          vectorised call; 'scatter' = per generation one ask job, one job per individual
          (for expensive engines, e.g. OpenFAST on SLURM) and one gather job (gens_per_step
          is then ignored); both give identical results
      failure_penalty:
        type: [number, "null"]
        default: null
        description: >
          scatter mode: objective given to an individual whose engine run still fails after
          evaluation_retries more attempts (its reason is recorded); null = the job fails
      evaluation_retries:
        type: integer
        minimum: 0
        default: 1
        description: scatter mode, further attempts of a failed evaluation before the penalty [-]
      max_failure_share:
        type: number
        minimum: 0
        maximum: 1
        default: 0.2
        description: >
          scatter mode, largest share of failed individuals in a generation; above it the GA
          stops with an error listing the failures [-]
      population:
        type: integer
        minimum: 2
        default: 60
        description: individuals per generation [-], >= 2
      gens_per_step:
        type: integer
        minimum: 1
        default: 10
        description: generations per workflow job, one checkpoint per job (does not change the result) [-]
      seed:
        type: integer
        minimum: 0
        default: 1
        description: GA seed [-]; with the problem name it seeds Python's random and NumPy
      hall_of_fame:
        type: integer
        minimum: 1
        default: 5
        description: best distinct individuals kept [-], >= elite
      elite:
        type: integer
        minimum: 0
        default: 1
        description: hall-of-fame individuals copied over the worst children each generation [-]
      tournament_size:
        type: integer
        minimum: 1
        default: 3
        description: individuals per selection tournament (DEAP selTournament) [-]
      crossover:
        enum: [sbx, blend]
        default: sbx
        description: bounded simulated binary crossover (DEAP cxSimulatedBinaryBounded) or blend (cxBlend, clipped)
      crossover_probability:
        type: number
        minimum: 0
        maximum: 1
        default: 0.9
        description: probability that a pair of children is crossed [-]
      crossover_eta:
        type: number
        exclusiveMinimum: 0
        default: 15.0
        description: SBX crowding degree [-] (larger = children closer to their parents)
      blend_alpha:
        type: number
        minimum: 0
        default: 0.5
        description: blend-crossover extent [-]
      mutation:
        enum: [polynomial]
        default: polynomial
        description: bounded polynomial mutation (DEAP mutPolynomialBounded)
      mutation_probability:
        type: number
        minimum: 0
        maximum: 1
        default: 0.3
        description: probability that a child is mutated [-]
      mutation_eta:
        type: number
        exclusiveMinimum: 0
        default: 20.0
        description: polynomial-mutation crowding degree [-]
      gene_mutation_probability:
        type: [number, "null"]
        minimum: 0
        maximum: 1
        default: null
        description: probability that each gene of a mutated child changes [-]; null = 1/number of genes
  detection_scheme:
    type: object
    description: >
      GA problem of one detector (Table 2 bounds, generations); the scheme's name is its
      controller name in schedule.controllers and its row label in Tables 3 and 7
    additionalProperties: false
    required: [detector, genes, generations]
    properties:
      detector:
        enum: [cssc, fssc]
        description: "detector of the scheme (eqs 3-7): cssc = weighted past window, fssc = plus forecast waves of (t, t + P3]"
      forecast:
        enum: [designed, dswp]
        description: >
          FSSC future waves (fssc only): designed = the designed train itself (the study's
          perfect-knowledge assumption); dswp = zero up-crossing waves of the linear DSWP
          forecast from the upstream probe (results/forecast/{test}.nc), cut to its
          predictable zone
      generations:
        type: integer
        minimum: 1
        description: GA generations after the initial population [-] (paper 40 for CSSC, 60 for FSSC)
      genes:
        type: object
        description: "gene bounds (Table 2): P1 = past window [s], P2 = weight shape [-], P3 = future window [s], P4 = forecast weight [-]"
        additionalProperties: false
        required: [P1, P2]
        properties:
          P1: {$ref: "#/$defs/bounds"}
          P2: {$ref: "#/$defs/bounds"}
          P3: {$ref: "#/$defs/bounds"}
          P4: {$ref: "#/$defs/bounds"}
    if: {properties: {detector: {const: fssc}}}
    then:
      required: [forecast]
      properties: {genes: {required: [P1, P2, P3, P4]}}
    else:
      properties: {genes: {not: {anyOf: [{required: [P3]}, {required: [P4]}]}}}
      not: {required: [forecast]}

properties:
  study:
    type: string
    pattern: "^[A-Za-z0-9][A-Za-z0-9_.-]*$"
    default: fowtwin
    description: short study name (letters, digits, . _ -), used in archive names

  waves:
    type: object
    additionalProperties: false
    default: {}
    description: wave synthesis and spectral estimation settings
    properties:
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: sample step of wave trains [s], (0, 1]
      n_components:
        type: integer
        minimum: 10
        maximum: 20000
        default: 500
        description: d, number of random component frequencies between the cut-offs (eq. 1) [-]
      alpha:
        type: number
        exclusiveMinimum: 0
        default: 320.0
        description: JONSWAP alpha of eq. 1 before the spectrum is scaled to the target Hs [-]
      cutoff:
        enum: [table, rule]
        default: table
        description: cut-off frequencies from Table 1 ('table') or from the relative-peak rule ('rule')
      cutoff_fraction:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.001
        description: relative-peak rule, keep frequencies where S(f) > fraction * max S [-]
      apply_c_cal:
        type: boolean
        default: false
        description: multiply the synthesised amplitudes by c_cal (the basin paddle command)
      seeds:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 0}
        default: [1, 2, 3, 4, 5]
        description: seeds of the sea-state block trains [-]
      durations:
        type: object
        additionalProperties: false
        default: {1h: 3600, 3h: 10800}
        description: lengths of the sea-state block trains [s]; 3h is the reference of eq. 2
        required: [1h, 3h]
        properties:
          1h: {type: number, exclusiveMinimum: 0, description: 'short train length [s]'}
          3h: {type: number, exclusiveMinimum: 0, description: 'reference train length [s]'}
      spectrum_df:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 0.0005
        description: frequency step of the tabulated spectra [Hz]
      welch_segment_s:
        type: number
        minimum: 10
        default: 600
        description: Welch segment length for spectral estimates of records [s]
      convergence_step_s:
        type: number
        exclusiveMinimum: 0
        default: 300
        description: step of the leading-record lengths t of e(t), eq. 2 [s]

  sea_states:
    type: object
    minProperties: 1
    description: sea-state building blocks (Table 1), keyed by name (SS1, SS2, ...)
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/sea_state"}

  tests:
    type: object
    minProperties: 1
    description: sea-state-varying test trains, keyed by name (gradual, storm, ...)
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties: {$ref: "#/$defs/test"}

  engine:
    type: object
    additionalProperties: false
    default: {}
    description: simulation engine selection and engine-specific settings (DESIGN section 3)
    properties:
      name:
        enum: [surrogate, openfast, auto]
        default: surrogate
        description: >
          engine of every simulation: the built-in 'surrogate', the user's 'openfast'
          executable, or 'auto' (OpenFAST when an executable is found, else the surrogate)
      deck_dir:
        type: [string, "null"]
        default: null
        description: base OpenFAST deck folder; null = the IEA-15-240-RWT-UMaineSemi deck of rosco
      surrogate:
        type: object
        additionalProperties: false
        default: {}
        description: settings of the built-in surrogate engine (fowtwin.model.build_model)
        properties:
          radiation_dt:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.2
            description: sample step of the radiation impulse response for the ERA fit [s], (0, 1]
          radiation_tmax:
            type: number
            minimum: 10
            maximum: 600
            default: 60
            description: length of the sampled radiation impulse response [s], 10 to 600
          heave_states:
            type: integer
            minimum: 2
            maximum: 40
            default: 8
            description: states of the heave radiation-memory fit [-], 2 to 40
          surge_pitch_states:
            type: integer
            minimum: 2
            maximum: 60
            default: 20
            description: states of the coupled surge-pitch radiation-memory fit [-], 2 to 60
          mooring_dynamics:
            enum: [moordyn, none]
            default: moordyn
            description: >
              mooring-line inertia and damping: identified from forced fairlead motion of the
              deck's MoorDyn file with the moordyn package ('moordyn'), or none (quasi-static)
          mooring_amplitudes:
            type: array
            minItems: 3
            maxItems: 3
            items: {type: number, exclusiveMinimum: 0}
            default: [2.0, 1.0, 1.5]
            description: forcing amplitudes of the MoorDyn identification, surge [m], heave [m], pitch [deg]; > 0
          mooring_cycles:
            type: integer
            minimum: 1
            maximum: 20
            default: 2
            description: analysed cycles per MoorDyn identification run [-], 1 to 20
          tower_flexibility:
            enum: [quasi_static, rigid]
            default: quasi_static
            description: >
              the first tower fore-aft mode of ElastoDyn condensed quasi-statically into the
              hull DOFs (Guyan): longer pitch period, tower sag in TwrBsMyt; or a rigid tower
          mooring_waves:
            type: [object, "null"]
            additionalProperties: false
            default: {}
            description: >
              in-wave mooring-line damping (issue #12): the surge and pitch identification
              repeated in MoorDyn with the wave-frequency hull motion of this reference sea
              superposed (the line drag then also sees the wave-frequency fairlead motion);
              at run time the line damping follows each record's rms fairlead velocity.
              null = calm identification only
            properties:
              Hs: {type: number, exclusiveMinimum: 0, default: 8.1, description: 'reference significant wave height [m]'}
              Tp: {type: number, exclusiveMinimum: 0, default: 12.8, description: 'reference peak period [s]'}
              gamma: {type: number, minimum: 1, default: 2.75, description: 'reference JONSWAP peak enhancement [-]'}
              cycles: {type: integer, minimum: 1, maximum: 20, default: 4, description: 'analysed cycles per in-wave run [-]'}
              seed: {type: integer, minimum: 0, default: 0, description: 'phase seed of the reference sea [-]'}
      openfast:
        type: object
        additionalProperties: false
        default: {}
        description: settings of the OpenFAST engine (fowtwin.engines.openfast.simulate options)
        properties:
          executable:
            type: [string, "null"]
            default: null
            description: >
              OpenFAST executable, a path or a command on PATH; null = $FOWTWIN_OPENFAST if
              set, else 'openfast' on PATH
          timeout_s:
            type: number
            exclusiveMinimum: 0
            default: 7200
            description: wall-clock limit of one OpenFAST run [s], > 0; the run is killed after it
          retries:
            type: integer
            minimum: 0
            maximum: 10
            default: 1
            description: Snakemake retries of a failed run job [-], 0 to 10
          full:
            type: object
            additionalProperties: false
            default: {}
            description: settings of fidelity 'full' (the base deck's DOFs and outputs)
            properties:
              dt:
                type: number
                exclusiveMinimum: 0
                maximum: 0.1
                default: 0.025
                description: glue-code integration step DT [s], (0, 0.1]; the case output step must be a whole multiple
          simplified:
            type: object
            additionalProperties: false
            default: {}
            description: >
              settings of fidelity 'simplified' (larger DT, only fowtwin's channels, blade,
              drivetrain, yaw, tower, sway, roll and yaw DOFs off; openfast_templates/simplified.yaml)
            properties:
              dt:
                type: number
                exclusiveMinimum: 0
                maximum: 0.1
                default: 0.05
                description: glue-code integration step DT [s], (0, 0.1]; the case output step must be a whole multiple
          second_order:
            type: boolean
            default: true
            description: HydroDyn second-order difference-frequency wave loads (full QTF, DiffQTF 12) on/off
          wind:
            type: boolean
            default: false
            description: keep the base deck's aerodynamics and steady 15 m/s wind; false = waves only (basin test)
          output_format:
            enum: [binary, compressed, text]
            default: binary
            description: OpenFAST output file, float64 .outb (binary), 16-bit .outb (compressed) or .out (text)
          wave_low_cutoff:
            type: number
            minimum: 0
            default: 0.0
            description: SeaState WvLowCOff applied to the supplied elevation [rad s-1], >= 0
          wave_high_cutoff:
            type: [number, "null"]
            exclusiveMinimum: 0
            default: null
            description: SeaState WvHiCOff [rad s-1], > wave_low_cutoff; null = Nyquist pi/WaveDT
          keep_outputs:
            type: boolean
            default: true
            description: keep deck and raw output of finished cases; false keeps only log, summary and harvested result
          max_mean_heave_m:
            type: number
            exclusiveMinimum: 0
            default: 5.0
            description: a run whose mean PtfmHeave exceeds this magnitude is rejected as unphysical [m], > 0

  tmd:
    type: object
    additionalProperties: false
    default: {}
    description: the three vertical hull TMDs
    properties:
      mass:
        type: number
        exclusiveMinimum: 0
        default: 686000.0
        description: m, mass of each TMD [kg] (eq. 8)
      stc_files:
        type: [array, "null"]
        items: {type: string}
        minItems: 3
        maxItems: 3
        default: null
        description: >
          StC input files giving the at-rest positions (StC_P_X/Y/Z) of TMDs 1..3; null = the
          deck's StC-Force-Col1..3.dat next to the base deck folder
      stroke_limit_m:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: >
          L, TMD stroke limit: end stops at +-L from the rest position [m]; null = the stop
          positions StC_Z_PSP/NSP of fowtwin's StC template (openfast_templates/hull_tmd_StC.dat,
          10 m: the column keel). OpenFAST decks write real stops there; the surrogate (no
          stops) flags every excursion past it; the lookup GA penalises P(|x| > L)
      stop_stiffness:
        type: number
        minimum: 0
        default: 1.0e+7
        description: end-stop spring stiffness StC_Z_KS of the OpenFAST decks [N m-1] (0 = inactive stops)
      stop_damping:
        type: number
        minimum: 0
        default: 1.0e+6
        description: end-stop damping StC_Z_CS of the OpenFAST decks, acting while moving into a stop [N s m-1]

  characterization:
    type: object
    additionalProperties: false
    default: {}
    description: characterization tests of the model (static position, offset test, free decay, TMD SID)
    properties:
      offset:
        type: object
        additionalProperties: false
        default: {}
        description: quasi-static mooring offset test (fig 12)
        properties:
          max_m:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 20.0
            description: largest surge offset of the test, applied from -max_m to +max_m [m], (0, 100]
          n:
            type: integer
            minimum: 3
            maximum: 401
            default: 41
            description: number of equally spaced offsets [-], 3 to 401
      free_decay:
        type: object
        additionalProperties: false
        default: {}
        description: heave and pitch free decays with the TMDs locked (fig 13)
        properties:
          heave_m:
            type: number
            exclusiveMinimum: 0
            maximum: 10
            default: 2.0
            description: initial heave offset [m], (0, 10]
          pitch_deg:
            type: number
            exclusiveMinimum: 0
            maximum: 15
            default: 3.0
            description: initial pitch offset [deg], (0, 15]
          duration_s:
            type: number
            minimum: 60
            maximum: 7200
            default: 600
            description: length of each decay [s], 60 to 7200 (at least two natural periods)
          dt:
            type: number
            exclusiveMinimum: 0
            maximum: 0.2
            default: 0.02
            description: RK4 step of the nonlinear-drag decay [s], (0, 0.2]
      tmd_sid:
        type: object
        additionalProperties: false
        default: {}
        description: pink-noise system identification of the TMD set-points (Table 5, eq. 10)
        properties:
          periods_s:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 100}
            default: [6, 8, 10, 12, 15, 20, 25, 30]
            description: target periods of the stiffness set-points, K = (2 pi / T)^2 m [s]; at least two
          zeta:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.05
            description: damping ratio of the set-points, C = 2 zeta sqrt(K m) [-], (0, 1]
          duration_s:
            type: number
            minimum: 100
            maximum: 36000
            default: 1800
            description: length of one period of the periodic pink-noise force [s], 100 to 36000
          repeats:
            type: integer
            minimum: 1
            maximum: 10
            default: 3
            description: periods applied from rest; the last one is analysed [-], 1 to 10
          dt:
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
            default: 0.05
            description: time step [s], (0, 0.5]; must resolve the stiffest set-point
          force_rms_N:
            type: number
            exclusiveMinimum: 0
            default: 50000.0
            description: standard deviation of the pink-noise force on the TMD [N], > 0
          band_hz:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, exclusiveMinimum: 0}
            default: [0.01, 1.0]
            description: frequency band of the pink noise [Hz], increasing pair
          hull:
            enum: [free, fixed]
            default: free
            description: TMD on the floating hull (free) or on a fixed base (fixed, exact SDOF)
          fit_mass:
            type: boolean
            default: true
            description: fit the effective moving mass too (else the TMD mass is imposed)
          seed:
            type: integer
            minimum: 0
            default: 0
            description: seed of the pink noise [-]

  detection:
    type: object
    additionalProperties: false
    default: {}
    description: sea-state detection (PSSC/CSSC/FSSC, eqs 3-7) and its GA (Tables 2-3)
    properties:
      update_interval_s:
        type: number
        exclusiveMinimum: 0
        default: 30
        description: time between detector updates (evaluation instants of eq. 7) [s]
      min_waves:
        type: integer
        minimum: 1
        default: 3
        description: fewer waves with positive weight in a window -> the previous estimate is held [-]
      future_window_s:
        type: [number, "null"]
        exclusiveMinimum: 0
        default: null
        description: >
          P3 = Delta t_F of every fssc scheme fixed at this value [s] (the forecast horizon;
          the value-of-forecast sweep sets it); null = tuned by the GA within genes.P3
      schemes:
        type: object
        default:
          cssc: {detector: cssc, generations: 40, genes: {P1: [100, 3600], P2: [0, 1]}}
          fssc: {detector: fssc, forecast: designed, generations: 60, genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
          fssc_dswp: {detector: fssc, forecast: dswp, generations: 60, genes: {P1: [100, 3600], P2: [0, 1], P3: [30, 120], P4: [1, 5]}}
        description: >
          GA-tuned detection schemes by name (PSSC is evaluated with the CSSC's best P1, so
          'pssc' is reserved, as are the baselines 'locked' and 'passive')
        minProperties: 1
        propertyNames: {pattern: "^(?!pssc$|locked$|passive$)[a-z][a-z0-9_]*$"}
        additionalProperties: {$ref: "#/$defs/detection_scheme"}
      ga:
        $ref: "#/$defs/ga_settings"
        default: {}

  forecast:
    type: object
    additionalProperties: false
    default: {}
    description: >
      wave forecast of the fssc schemes with forecast dswp (fowtwin.forecast): an upstream
      probe (results/waves/probes/{test}.nc) and the linear DSWP of the hull elevation
      (results/forecast/{test}.nc); the water depth is the model's water_depth
    properties:
      probe:
        type: object
        additionalProperties: false
        default: {}
        description: the virtual upstream probe, or measured probe records
        properties:
          distance_m:
            type: number
            exclusiveMinimum: 0
            maximum: 20000
            default: 2200.0
            description: L, probe distance upstream of the hull along the wave heading [m], (0, 20000]
          dt:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.1
            description: probe sample step [s], (0, 1]
          noise_fraction:
            type: number
            minimum: 0
            maximum: 1
            default: 0.0
            description: std of white Gaussian measurement noise as a fraction of the probe's Hs(t) [-], [0, 1]
          seed:
            type: integer
            minimum: 0
            default: 1
            description: noise seed [-] (combined with the test's seed)
          records:
            type: object
            default: {}
            description: >
              test name -> path of a measured probe record (netCDF with probe_elevation [m]
              on time [s], uniform step forecast.probe.dt, covering the test) used instead of
              the virtual probe; the record's distance is forecast.probe.distance_m
            additionalProperties: {type: string, minLength: 1}
      predictor:
        type: object
        additionalProperties: false
        default: {}
        description: linear DSWP (fowtwin.forecast.LinearWavePredictor)
        properties:
          window_s:
            type: [number, "null"]
            exclusiveMinimum: 0
            maximum: 7200
            default: null
            description: >
              T, fitted probe window [s], (0, 7200]; the zone includes the nowcast when
              T >= L / c_g,min; null = that shortest window (L / c_g,min of the test's
              significant band, rounded up to 10 s), e.g. when a sweep varies L
          regularisation:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.001
            description: ridge lambda of the fit relative to the mean diagonal of A^T A [-], (0, 1]
          energy_fraction:
            type: number
            exclusiveMinimum: 0.5
            exclusiveMaximum: 1
            default: 0.995
            description: share of each sea state's variance in its significant band, which sets the predictable zone [-], (0.5, 1)
          fallback:
            enum: [nan, zero]
            default: nan
            description: forecast value outside the predictable zone (flagged forecast_valid = 0 either way)
      horizon_s:
        type: number
        exclusiveMinimum: 0
        maximum: 1200
        default: 200.0
        description: longest horizon of results/forecast/{test}.nc [s], (0, 1200]; at least the P3 upper bound of every dswp scheme

  lookup:
    type: object
    additionalProperties: false
    default: {}
    description: damping lookup table (paper "Damping Coefficient Lookup Table Interpolation", Table 4)
    properties:
      seed:
        type: integer
        minimum: 0
        default: 1
        description: wave seed of the 1 h block trains the lookup GA runs on (one of waves.seeds) [-]
      n_waves:
        type: integer
        minimum: 3
        default: 40
        description: x_w, zero up-crossing waves in the region around H_max [-]
      ramp_s:
        type: number
        minimum: 0
        default: 200
        description: T_ramp, simulated time before the analysed waves [s]
      fidelity:
        enum: [simplified, full]
        default: simplified
        description: engine fidelity of the lookup runs (the study uses its simplified model)
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.1
        description: engine time step of the lookup runs [s]
      zeta_bounds:
        $ref: "#/$defs/bounds"
        default: [0.0, 1.0]
        description: >
          bounds of the damping ratio zeta [-], a design policy (the study keeps the TMDs
          underdamped, [0, 1]); the engines accept any zeta >= 0, so the upper bound may exceed 1
      stroke_exceedance:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.001
        description: >
          allowed probability P(|x| > tmd.stroke_limit_m) of the predicted (Gaussian) stroke;
          beyond it the lookup fitness is multiplied by P / stroke_exceedance [-]
      weights:
        type: object
        minProperties: 1
        default: {PtfmPitch: 1.0}
        description: fitness = sum of weight x std of each channel after the ramp (PtfmPitch in the study)
        propertyNames: {enum: [PtfmSurge, PtfmHeave, PtfmPitch, TwrBsMyt]}
        additionalProperties: {type: number, exclusiveMinimum: 0}
      generations:
        type: integer
        minimum: 1
        default: 20
        description: GA generations of each lookup problem [-]
      ga:
        $ref: "#/$defs/ga_settings"
        default: {}

  schedule:
    type: object
    additionalProperties: false
    default: {}
    description: TMD K/C schedules of the controllers (fig 9, eq 10)
    properties:
      controllers:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: string, pattern: "^[a-z][a-z0-9_]*$"}
        default: [locked, passive, pssc, cssc, fssc, fssc_dswp]
        description: >
          controllers simulated for every test: locked (TMDs locked, only their mass acts:
          the study's "fixed" case and the baseline of every ratio), passive (the design
          tuning of passive_sea_state for the whole test), pssc, or a detection scheme of
          detection.schemes (cssc, fssc, fssc_dswp, ...)
      passive_sea_state:
        type: string
        default: SS2
        description: >
          sea-state block whose lookup tuning the passive controller keeps for the whole test
          (the design sea state); the detector controllers start from it
      calibration:
        enum: [characterization, ideal]
        default: characterization
        description: >
          per-TMD calibration f0 = a k^b (eq. 10) from the TMD system identification of the
          characterization stage (Table 5), or the ideal spring-mass relation a = 1/(2 pi sqrt m), b = 1/2

  runs:
    type: object
    additionalProperties: false
    default: {}
    description: full simulations of every controller and test
    properties:
      fidelity:
        enum: [full, simplified]
        default: full
        description: engine fidelity of the runs
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.05
        description: engine time step (surrogate) and output step of the runs [s]
      jobs:
        enum: [case, test]
        default: case
        description: >
          jobs of the study's runs: case = one job per run (any engine; parallel under
          SLURM); test = every controller of one test in one job, the cases simulated one
          after another (cheap runs: needs an engine of fowtwin.workflow.BATCH_ENGINES,
          the surrogate)

  validation:
    type: object
    additionalProperties: false
    default: {}
    description: >
      validation of the surrogate against OpenFAST on the project's own decks (issue #12):
      reference cases, where their OpenFAST runs come from, and the comparison bands
    properties:
      reference:
        enum: [committed, openfast, none]
        default: committed
        description: >
          committed = the compact OpenFAST runs under tests/data/validation (nothing needs
          OpenFAST; each is checked to be the configured case); openfast = run them on the
          user's OpenFAST (engine.openfast settings); none = no validation in rule all (for
          configs whose cases have no references, e.g. the tiny CI config)
      seed:
        type: integer
        minimum: 0
        default: 21
        description: wave seed of the reference sea states (eq. 1 synthesis) [-]
      lead_in_s:
        type: number
        minimum: 400
        default: 400
        description: simulated from rest before the analysed record (>= 400 s) [s]
      duration_s:
        type: number
        minimum: 1800
        default: 1800
        description: analysed record length after the lead-in (>= 30 min) [s]
      dt:
        type: number
        exclusiveMinimum: 0
        maximum: 0.5
        default: 0.1
        description: output step of the reference runs and the surrogate's step [s]
      sea_states:
        type: array
        minItems: 1
        items: {type: string}
        default: [SS1, SS2, SS3, SS4]
        description: sea-state blocks run at each damping level (names of sea_states)
      zeta:
        type: object
        additionalProperties: false
        default: {}
        description: TMD damping ratios of the two damping levels (eq. 9), K tuned to Tp (eq. 8)
        properties:
          light: {type: number, minimum: 0, default: 0.1, description: 'light damping ratio [-]'}
          heavy: {type: number, minimum: 0, default: 0.8, description: 'heavy damping ratio [-]'}
      tuning_period_factor:
        type: number
        exclusiveMinimum: 0
        default: 1.0
        description: TMD tuning period of the sea-state cases as a multiple of the block's Tp (eq. 8) [-]
      scheduled:
        type: object
        additionalProperties: false
        default: {}
        description: the scheduled K/C case (one sea, K/C stepping every window_s)
        properties:
          sea_state: {type: string, default: SS3, description: sea-state block of the case}
          periods_s:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0}
            default: [10.0, 12.8, 16.0, 28.0]
            description: TMD tuning period of each window (eq. 8) [s]
          zeta:
            type: array
            minItems: 2
            items: {type: number, minimum: 0}
            default: [0.1, 0.8, 0.3, 0.1]
            description: TMD damping ratio of each window (eq. 9) [-]
          window_s: {type: number, exclusiveMinimum: 0, default: 550, description: 'window length [s]'}
      decay:
        type: object
        additionalProperties: false
        default: {}
        description: >
          the locked free decay: TMDs locked, still water; the hull starts at the deck's
          initial pose and decays to the static equilibrium
        properties:
          duration_s: {type: number, minimum: 200, default: 800, description: 'length of the decay [s]'}
      simplified:
        type: string
        default: SS2
        description: sea state of the simplified-fidelity case (paper fig 7, with the light damping)
      lf_cutoff_hz:
        type: number
        exclusiveMinimum: 0
        default: 0.05
        description: upper edge of the low-frequency band (pitch resonance, slow drift) [Hz]
      wave_band_hz:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0}
        default: [0.05, 0.25]
        description: the wave band of the band-limited std and correlation [Hz]

  postpro:
    type: object
    additionalProperties: false
    default: {}
    description: post-processing (figs 14-18, Table 7)
    properties:
      dofs:
        type: array
        minItems: 1
        uniqueItems: true
        items: {enum: [PtfmSurge, PtfmHeave, PtfmPitch, TwrBsMyt]}
        default: [PtfmHeave, PtfmPitch, TwrBsMyt]
        description: channels compared (Table 7 uses heave, pitch and TwrBsMyt)
      threshold:
        type: number
        exclusiveMinimum: 0
        exclusiveMaximum: 1
        default: 0.05
        description: RAO input filter, erase where the wave PSD <= threshold x its peak [-]
      bin_width_hz:
        type: number
        exclusiveMinimum: 0
        default: 0.005
        description: width of the frequency bins of dA [Hz]
      segment_s:
        type: number
        minimum: 10
        default: 600
        description: Welch segment length of the response spectra [s]
      skip_s:
        type: number
        minimum: 0
        default: 200
        description: start-up transient left out of the analysis [s]
      steepness_window:
        type: integer
        minimum: 1
        default: 50
        description: moving-average length of the steepness and H-T plots (fig 17) [waves]

  sweeps:
    type: object
    default: {}
    description: >
      named parameter sweeps (DESIGN section 6): each point runs the stages its aggregated file
      needs under results/sweeps/{name}/{point}/, merged into results/sweeps/{name}.nc
    propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [parameters, aggregate]
      properties:
        active:
          type: boolean
          default: false
          description: build this sweep with the 'sweeps' target (and 'all'); false = defined only
        combine:
          enum: [grid, zip]
          default: grid
          description: grid = every combination of the values; zip = the i-th values together
        parameters:
          type: object
          minProperties: 1
          description: parameter name (a coordinate of the aggregate) -> config key, values, units
          propertyNames: {pattern: "^[A-Za-z][A-Za-z0-9_]*$"}
          additionalProperties:
            type: object
            additionalProperties: false
            required: [key, values, units]
            properties:
              key:
                type: string
                pattern: "^[A-Za-z0-9_]+(\\.[A-Za-z0-9_]+)*$"
                description: dotted config key set at each point, e.g. tests.gradual.ramp_s
              values:
                type: array
                minItems: 1
                uniqueItems: true
                items:
                  oneOf:
                    - {type: number}
                    - {type: boolean}
                    - {type: string, pattern: "^[A-Za-z0-9.+-]+$"}
                description: values of the key (numbers, booleans or simple strings)
              units:
                type: string
                description: units of the values, e.g. s, kg, 1 (dimensionless)
        aggregate:
          type: object
          additionalProperties: false
          required: [file, variables]
          properties:
            file:
              type: string
              pattern: "^[A-Za-z0-9_.-]+(/[A-Za-z0-9_.-]+)*\\.nc$"
              description: each point's dataset to merge, relative to results/, e.g. waves/test_gradual.nc
            variables:
              type: array
              minItems: 1
              uniqueItems: true
              items: {type: string}
              description: variables of that file merged over the swept parameters
            statistic:
              enum: [std, mean, max, min, rms]
              default: std
              description: summary of each point over its other dimensions (summary figure)
