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

# --- Hull TMDs ------------------------------------------------------------------------------
tmd:
  mass: 686000.0             # m of each of the three TMDs [kg] (eq. 8)
