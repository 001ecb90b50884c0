# The one registry of fowtwin's names: every dataset variable, coordinate and dimension that a
# stage writes is listed here with its CF-parsable `units` and a `long_name` (plus a CF
# `standard_name` where one exists). `fowtwin.io.write_dataset` applies these attributes and
# refuses a variable that is neither here nor carries its own `units` and `long_name`.
# Engine outputs keep OpenFAST's channel names (STYLE 2.3). Glossary: docs/glossary.md.

# --- coordinates / dimensions --------------------------------------------------------------
time: {units: s, long_name: time since the start of the record}
frequency: {units: Hz, long_name: frequency}
sea_state: {units: "1", long_name: sea-state block name}
seed: {units: "1", long_name: random seed of the wave synthesis}
component: {units: "1", long_name: index of a harmonic wave component}
duration: {units: "1", long_name: record-length label}
record_length: {units: s, long_name: length of the analysed leading part of a record}
controller: {units: "1", long_name: TMD controller name}
tmd: {units: "1", long_name: tuned-mass-damper number}
generation: {units: "1", long_name: genetic-algorithm generation}
individual: {units: "1", long_name: genetic-algorithm individual}
gene: {units: "1", long_name: genetic-algorithm gene name}

# --- waves ---------------------------------------------------------------------------------
Wave1Elev: {units: m, long_name: wave elevation at the platform centre, standard_name: sea_surface_elevation}
variance_density: {units: m2 s, long_name: wave variance spectral density, standard_name: sea_surface_wave_variance_spectral_density}
Hs: {units: m, long_name: significant wave height (target), standard_name: sea_surface_wave_significant_height}
Tp: {units: s, long_name: peak wave period (target), standard_name: sea_surface_wave_period_at_variance_spectral_density_maximum}
gamma: {units: "1", long_name: JONSWAP peak-enhancement factor}
c_cal: {units: "1", long_name: basin wave-amplitude calibration coefficient (Table 1)}
f_low: {units: Hz, long_name: lower cut-off frequency (Table 1)}
f_high: {units: Hz, long_name: upper cut-off frequency (Table 1)}
f_low_rule: {units: Hz, long_name: lower cut-off frequency by the relative-peak rule}
f_high_rule: {units: Hz, long_name: upper cut-off frequency by the relative-peak rule}
f_low_used: {units: Hz, long_name: lower cut-off frequency used for synthesis}
f_high_used: {units: Hz, long_name: upper cut-off frequency used for synthesis}
alpha_scaled: {units: "1", long_name: JONSWAP alpha after scaling to the target Hs (eq. 1 uses 320 before scaling)}
m0: {units: m2, long_name: zeroth spectral moment of the full spectrum}
m0_band: {units: m2, long_name: zeroth spectral moment between the cut-offs used}
component_frequency: {units: Hz, long_name: frequency of a harmonic wave component}
component_amplitude: {units: m, long_name: amplitude of a harmonic wave component}
component_phase: {units: rad, long_name: phase of a harmonic wave component}
relative_error: {units: "1", long_name: relative error of m0 of the leading record part against the 3 h record (eq. 2)}
Hs_estimated: {units: m, long_name: significant wave height estimated as 4 sqrt(m0) of a record}
Tp_estimated: {units: s, long_name: peak period of the smoothed spectrum of a record}
H13: {units: m, long_name: significant wave height by zero up-crossing (mean of the highest third)}
T13: {units: s, long_name: significant wave period by zero up-crossing (mean period of the highest third)}
Hmax: {units: m, long_name: largest zero up-crossing wave height}
Hs_target: {units: m, long_name: designed significant wave height of the test}
Tp_target: {units: s, long_name: designed peak period of the test}
block: {units: "1", long_name: index of the sea-state block that is active (the new block from the start of each ramp)}
block_weight: {units: "1", long_name: shape-function weight of each sea-state block (N1 and N2 in ramps; sums to 1)}
block_start: {units: s, long_name: start time of each block in the test}
block_end: {units: s, long_name: end time of each block in the test (the next block's start)}

# --- engine outputs (OpenFAST channel names and units) -------------------------------------
PtfmSurge: {units: m, long_name: platform surge displacement}
PtfmSway: {units: m, long_name: platform sway displacement}
PtfmHeave: {units: m, long_name: platform heave displacement}
PtfmRoll: {units: degree, long_name: platform roll angle}
PtfmPitch: {units: degree, long_name: platform pitch angle}
PtfmYaw: {units: degree, long_name: platform yaw angle}
TwrBsMyt: {units: kN m, long_name: tower-base fore-aft bending moment}
SStC1_ZQ: {units: m, long_name: stroke of hull TMD 1}
SStC2_ZQ: {units: m, long_name: stroke of hull TMD 2}
SStC3_ZQ: {units: m, long_name: stroke of hull TMD 3}
SStC1_ZQD: {units: m s-1, long_name: stroke velocity of hull TMD 1}
SStC2_ZQD: {units: m s-1, long_name: stroke velocity of hull TMD 2}
SStC3_ZQD: {units: m s-1, long_name: stroke velocity of hull TMD 3}
SStC1_Fzi: {units: N, long_name: vertical force of hull TMD 1 on the platform}
SStC2_Fzi: {units: N, long_name: vertical force of hull TMD 2 on the platform}
SStC3_Fzi: {units: N, long_name: vertical force of hull TMD 3 on the platform}

# --- TMD schedules -------------------------------------------------------------------------
stiffness: {units: N m-1, long_name: TMD spring stiffness}
damping: {units: N s m-1, long_name: TMD damping coefficient}
