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
schedule_time: {units: s, long_name: TMD schedule switch instant (each row holds from then on)}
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
PtfmTVxi: {units: m s-1, long_name: platform surge velocity (global x)}
PtfmTVzi: {units: m s-1, long_name: platform heave velocity (global z)}
PtfmRVyi: {units: degree s-1, long_name: platform pitch rate (about global y)}
B1AddFxi: {units: N, long_name: HydroDyn additional (AddBQuad/AddBLin/AddCLin) surge force on the platform}
B1AddFzi: {units: N, long_name: HydroDyn additional (AddBQuad/AddBLin/AddCLin) heave force on the platform}
B1AddMyi: {units: N m, long_name: HydroDyn additional (AddBQuad/AddBLin/AddCLin) pitch moment on the platform}
B1WvsF2xi: {units: N, long_name: second-order difference-frequency wave surge force (HydroDyn)}
B1WvsF2zi: {units: N, long_name: second-order difference-frequency wave heave force (HydroDyn)}
B1WvsM2yi: {units: N m, long_name: second-order difference-frequency wave pitch moment (HydroDyn)}
Wave1Elev_input: {units: m, long_name: wave elevation supplied to the engine at the platform centre (first order)}
input_time: {units: s, long_name: time of the supplied wave elevation}
SStC1_Fzl: {units: N, long_name: force of hull TMD 1 on the platform along its axis (StC local z)}
SStC2_Fzl: {units: N, long_name: force of hull TMD 2 on the platform along its axis (StC local z)}
SStC3_Fzl: {units: N, long_name: force of hull TMD 3 on the platform along its axis (StC local z)}

# --- TMD schedules -------------------------------------------------------------------------
stiffness: {units: N m-1, long_name: TMD spring stiffness}
damping: {units: N s m-1, long_name: TMD damping coefficient}
locked: {units: "1", long_name: "1 = TMDs locked to the hull for the whole run (their only influence is their mass; stiffness and damping NaN)"}

# --- genetic algorithm checkpoints (fowtwin.ga; results/ga/{problem}/gen{g:03d}.nc) ---------
rank: {units: "1", long_name: "hall-of-fame rank (0 = best)"}
mt_word: {units: "1", long_name: "index of a word of the Mersenne-Twister state of Python's random module"}
ga_population: {units: "1", long_name: "genes of the population after the generation (gene units in attribute ga_gene_units)"}
ga_fitness: {units: "1", long_name: "objective of each individual of the population (minimised)"}
ga_offspring: {units: "1", long_name: "genes of the children of the next generation awaiting evaluation"}
ga_offspring_fitness: {units: "1", long_name: "objective of each child (NaN = still to evaluate)"}
ga_hof_genes: {units: "1", long_name: "genes of the hall of fame (best distinct individuals found)"}
ga_hof_fitness: {units: "1", long_name: "objective of the hall-of-fame individuals"}
ga_gene_lower: {units: "1", long_name: "lower bound of each gene"}
ga_gene_upper: {units: "1", long_name: "upper bound of each gene"}
ga_nevals: {units: "1", long_name: "objective evaluations in the generation"}
ga_fitness_min: {units: "1", long_name: "smallest objective of the population"}
ga_fitness_mean: {units: "1", long_name: "mean objective of the population"}
ga_fitness_max: {units: "1", long_name: "largest objective of the population"}
ga_fitness_std: {units: "1", long_name: "standard deviation of the objective of the population"}
ga_best_genes_history: {units: "1", long_name: "genes of the best individual found up to the generation"}
ga_random_state: {units: "1", long_name: "Mersenne-Twister state words of Python's random module, random.getstate() item 1"}
ga_random_gauss_next: {units: "1", long_name: "cached Gaussian value of Python's random module (NaN = None)"}
ga_best_genes: {units: "1", long_name: "genes of the best individual of the run"}
ga_best_fitness: {units: "1", long_name: "objective of the best individual of the run"}

# --- sea-state detection (fowtwin.detection; results/detection/{scheme}_{test}.nc) ----------
Hs_detected: {units: m, long_name: "significant wave height detected (weighted H1/3 of the detector window)"}
Te_detected: {units: s, long_name: "wave period detected, Te (weighted T1/3 of the detector window)"}
n_waves_window: {units: "1", long_name: "zero up-crossing waves with positive weight in the detector window"}
estimate_held: {units: "1", long_name: "1 where the window held too few waves and the previous estimate was kept"}
detection_objective: {units: "1", long_name: "detection objective of eq. 7, mean of half the absolute Hs (m) and period (s) errors"}
P1: {units: s, long_name: "past window length of the detector, P1 = Δt_p"}
P2: {units: "1", long_name: "shape of the past weight, P2 = b Δt_p / 2 (eq. 6)"}
P3: {units: s, long_name: "future (forecast) window length of the FSSC, P3 = Δt_F"}
P4: {units: "1", long_name: "weight of forecast waves of the FSSC, P4 = w_F"}

# --- surrogate model and characterization (issue 4) ----------------------------------------
dof: {units: "1", long_name: "platform degree of freedom (surge, heave, pitch)"}
dof2: {units: "1", long_name: platform degree of freedom (second matrix index)}
line: {units: "1", long_name: mooring line number}
case: {units: "1", long_name: index of a parameter set in a batch}
offset: {units: m, long_name: imposed quasi-static surge offset}
setpoint: {units: "1", long_name: index of a TMD stiffness set-point}
cycle: {units: "1", long_name: index of a free-decay half cycle}
period: {units: s, long_name: free-decay natural period (mean of zero up-crossing periods)}
fairlead_tension: {units: N, long_name: mooring line tension at the fairlead}
surge_force: {units: N, long_name: mooring restoring force in surge}
decay_amplitude: {units: m or rad, long_name: mean amplitude of two successive free-decay peaks}
decay_damping_ratio: {units: "1", long_name: damping ratio from the logarithmic decrement of successive peaks}
stiffness_setpoint: {units: N m-1, long_name: commanded TMD stiffness of the set-point}
damping_setpoint: {units: N s m-1, long_name: commanded TMD damping of the set-point}
stiffness_identified: {units: N m-1, long_name: TMD stiffness identified from the force-stroke FRF}
damping_identified: {units: N s m-1, long_name: TMD damping identified from the force-stroke FRF}
mass_identified: {units: kg, long_name: TMD effective mass identified from the force-stroke FRF}
frequency_identified: {units: Hz, long_name: TMD natural frequency identified from the force-stroke FRF}
zeta_identified: {units: "1", long_name: TMD damping ratio identified from the force-stroke FRF}
frequency_target: {units: Hz, long_name: theoretical TMD natural frequency sqrt(k/m)/(2 pi) of the set-point}
calibration_a: {units: Hz, long_name: "calibration factor a of f0 = a k^b (eq. 10), k in N m-1"}
calibration_b: {units: "1", long_name: calibration exponent b of f0 = a k^b (eq. 10)}
ga_individual_genes: {units: "1", long_name: "genes of one child evaluated by its own job (scatter/gather GA)"}
ga_individual_fitness: {units: "1", long_name: "objective of one child evaluated by its own job (scatter/gather GA)"}

# --- lookup, schedules, post-processing (fowtwin.lookup, .schedule, .postpro) --------------
wave: {units: "1", long_name: "index of a zero up-crossing wave"}
comparison: {units: "1", long_name: "controller comparison dA1/dA2, e.g. fssc/cssc"}
Te: {units: s, long_name: "wave period the TMDs are tuned to (zero up-crossing T1/3)"}
zeta: {units: "1", long_name: "TMD damping ratio (eq. 9)"}
evaluation: {units: "1", long_name: "index of an individual the lookup GA evaluated (sorted by zeta)"}
landscape_zeta: {units: "1", long_name: "damping ratio zeta of an individual the lookup GA evaluated (NaN = padding)"}
landscape_fitness: {units: "1", long_name: "lookup-GA fitness of that individual (NaN = padding)"}

# --- surrogate model (fowtwin.model.build; results/model/surrogate.nc) ----------------------
# Unit convention of the hull quantities on `dof` = (surge, heave, pitch), whose coordinates
# are in m, m and rad. CF has no unit for a quantity that mixes translations and rotations, so:
# - on `dof` alone, `units` is "<translation>; <rotation>": the unit of the surge and heave
#   entries, then of the pitch entry (e.g. equilibrium "m; rad");
# - on (`dof`, `dof2`), `units` is "<tt>; <tr>; <rt>; <rr>": the unit of the entries whose row
#   and column are translation-translation, translation-rotation, rotation-translation and
#   rotation-rotation (row = force or moment, column = motion). Each part is CF-parsable.
wamit_omega: {units: rad s-1, long_name: WAMIT radiation frequency}
excitation_omega: {units: rad s-1, long_name: WAMIT excitation frequency}
qtf_omega1: {units: rad s-1, long_name: QTF first frequency}
qtf_omega2: {units: rad s-1, long_name: QTF second frequency}
rad_state: {units: "1", long_name: radiation state index}
rad_state2: {units: "1", long_name: radiation state index}
mass_matrix: {units: "kg; kg m; kg m; kg m2", long_name: rigid-body mass matrix about the PRP (TMDs locked)}
added_mass_inf: {units: "kg; kg m; kg m; kg m2", long_name: infinite-frequency added mass}
added_mass_zero: {units: "kg; kg m; kg m; kg m2", long_name: zero-frequency added mass}
hydrostatic_stiffness: {units: "N m-1; N rad-1; N; N m rad-1", long_name: WAMIT hydrostatic restoring}
gravity_stiffness: {units: "N m-1; N rad-1; N; N m rad-1", long_name: gravity restoring -g sum(m z)}
mooring_stiffness: {units: "N m-1; N rad-1; N; N m rad-1", long_name: MoorPy mooring stiffness at equilibrium}
additional_stiffness: {units: "N m-1; N rad-1; N; N m rad-1", long_name: HydroDyn AddCLin}
restoring_stiffness: {units: "N m-1; N rad-1; N; N m rad-1", long_name: total linear restoring of the hull}
linear_damping: {units: "N s m-1; N s rad-1; N s; N m s rad-1", long_name: HydroDyn AddBLin}
quadratic_damping: {units: "N s2 m-2; N s2 rad-2; N s2 m-1; N m s2 rad-2", long_name: HydroDyn AddBQuad}
mooring_added_mass: {units: "kg; kg m; kg m; kg m2", long_name: mooring-line added inertia}
mooring_damping: {units: "N s m-1; N s rad-1; N s; N m s rad-1", long_name: mooring-line linear damping}
tower_mass_correction: {units: "kg; kg m; kg m; kg m2", long_name: hull mass added by the quasi-statically condensed tower fore-aft mode}
tower_stiffness_correction: {units: "N m-1; N rad-1; N; N m rad-1", long_name: hull stiffness added by the condensed tower mode (gravity of the tilted tower)}
tower_deflection: {units: "m m-1; m rad-1", long_name: quasi-static tower-top fore-aft deflection per unit hull DOF}
twr_Sq: {units: kg m, long_name: tower-base moment per tower-top acceleration of the tower mode}
twr_Gq: {units: N, long_name: tower-base gravity moment per tower-top deflection}
tower_frequency_fixed_base: {units: Hz, long_name: fixed-base frequency of the first tower fore-aft mode}
deck_initial_pose: {units: "m; m; rad", long_name: "initial platform surge, heave, pitch of the deck (ElastoDyn; where OpenFAST starts)"}
mooring_wave_damping: {units: "N s m-1; N s rad-1; N s; N m s rad-1", long_name: increment of the mooring-line damping in the reference sea over the calm value (surge and pitch)}
mooring_wave_velocity: {units: m s-1, long_name: rms fairlead velocity of the reference sea of the in-wave line damping}
mooring_calm_velocity: {units: m s-1, long_name: rms fairlead velocity of the calm line-damping identification}
fairlead_position: {units: m, long_name: body-fixed position of each mooring fairlead}
xyz: {units: "1", long_name: body-fixed axis}
radiation_fit_error: {units: "1", long_name: max error of the radiation fit in band}
added_mass: {units: "kg; kg m; kg m; kg m2", long_name: WAMIT added mass A(w)}
radiation_damping: {units: "N s m-1; N s rad-1; N s; N m s rad-1", long_name: WAMIT radiation damping B(w)}
excitation_re: {units: "N m-1; N", long_name: "first-order excitation per unit amplitude, real part"}
excitation_im: {units: "N m-1; N", long_name: "first-order excitation per unit amplitude, imaginary part"}
qtf_re: {units: "N m-2; N m-1", long_name: "difference-frequency QTF, real part"}
qtf_im: {units: "N m-2; N m-1", long_name: "difference-frequency QTF, imaginary part"}
radiation_A: {units: s-1, long_name: radiation memory state matrix}
radiation_B: {units: "1", long_name: "radiation memory input matrix (the states integrate the hull velocities: m or rad)"}
radiation_C: {units: "N m-1; N rad-1; N; N m rad-1", long_name: radiation memory output matrix}
equilibrium: {units: "m; rad", long_name: "static equilibrium (surge, heave, pitch)"}
equilibrium_tension: {units: N, long_name: fairlead tension at rest}
natural_period_quasistatic: {units: s, long_name: "natural period, TMDs locked, no line dynamics"}
mooring_fit_residual: {units: "1", long_name: rms residual of the MoorDyn harmonic fit}
mooring_forcing_period: {units: s, long_name: period of the MoorDyn forced-motion run}
natural_period_locked: {units: s, long_name: "natural period, TMDs locked"}
tmd_x: {units: m, long_name: TMD x position}
tmd_y: {units: m, long_name: TMD y position}
tmd_z: {units: m, long_name: TMD z position}
tmd_mass: {units: kg, long_name: TMD mass}
total_mass: {units: kg, long_name: total mass of the ElastoDyn model}
first_moment_x: {units: kg m, long_name: sum(m x) of all masses}
first_moment_z: {units: kg m, long_name: sum(m z) of all masses}
buoyancy: {units: N, long_name: buoyancy rho g V0 at rest}
weight: {units: N, long_name: total weight}
mooring_vertical_force: {units: N, long_name: mooring vertical force at rest}
water_density: {units: kg m-3, long_name: water density WtrDens}
gravity: {units: m s-2, long_name: gravity of the deck}
water_depth: {units: m, long_name: water depth WtrDpth}
tower_base_height: {units: m, long_name: TowerBsHt}
twr_S: {units: kg m, long_name: sum m (z - z_base) above the tower base}
twr_Sx: {units: kg m, long_name: sum m x above the tower base}
twr_J: {units: kg m2, long_name: sum m ((z - z_base) z + x^2) above the tower base}
diff_cutoff_high: {units: rad s-1, long_name: upper difference-frequency cut-off WvHiCOffD}
diff_cutoff_low: {units: rad s-1, long_name: lower difference-frequency cut-off WvLowCOffD}
optionA_PtfmMass: {units: kg, long_name: ElastoDyn PtfmMass with the TMD mass removed}
optionA_PtfmCMxt: {units: m, long_name: ElastoDyn PtfmCMxt with the TMD mass removed}
optionA_PtfmCMzt: {units: m, long_name: ElastoDyn PtfmCMzt with the TMD mass removed}
optionA_PtfmRIner: {units: kg m2, long_name: ElastoDyn PtfmRIner with the TMD mass removed}
optionA_PtfmPIner: {units: kg m2, long_name: ElastoDyn PtfmPIner with the TMD mass removed}
optionA_PtfmYIner: {units: kg m2, long_name: ElastoDyn PtfmYIner with the TMD mass removed}
part_mass_platform: {units: kg, long_name: mass of the platform}
part_x_platform: {units: m, long_name: x of the platform CM}
part_z_platform: {units: m, long_name: z of the platform CM}
part_mass_tower: {units: kg, long_name: mass of the tower}
part_x_tower: {units: m, long_name: x of the tower CM}
part_z_tower: {units: m, long_name: z of the tower CM}
part_mass_yaw_bearing: {units: kg, long_name: mass of the yaw_bearing}
part_x_yaw_bearing: {units: m, long_name: x of the yaw_bearing CM}
part_z_yaw_bearing: {units: m, long_name: z of the yaw_bearing CM}
part_mass_nacelle: {units: kg, long_name: mass of the nacelle}
part_x_nacelle: {units: m, long_name: x of the nacelle CM}
part_z_nacelle: {units: m, long_name: z of the nacelle CM}
part_mass_hub: {units: kg, long_name: mass of the hub}
part_x_hub: {units: m, long_name: x of the hub CM}
part_z_hub: {units: m, long_name: z of the hub CM}
part_mass_blades: {units: kg, long_name: mass of the blades}
part_x_blades: {units: m, long_name: x of the blades CM}
part_z_blades: {units: m, long_name: z of the blades CM}

# --- post-processing datasets (fowtwin.postpro; results/postpro/responses_*.nc, steepness_*.nc)
# The per-DOF variables rao_{dof}/bin_area_{dof} and the window-dependent moving averages carry
# their own attributes (their units or long names depend on the DOF or the window).
wave_psd: {units: m2 s, long_name: "PSD of the block's weighted elevation"}
bin_ratio: {units: "1", long_name: ratio of bin areas dA1/dA2}
bin: {units: Hz, long_name: frequency-bin centre}
bin_period: {units: s, long_name: period of the bin centre}
steepness: {units: "1", long_name: deep-water wave steepness H/L}
height_fit: {units: "1", long_name: "coefficients of the 2nd-order fit H(T), highest power first (m s-k)"}
power: {units: "1", long_name: power of T}

# --- wave forecast (fowtwin.forecast: virtual upstream probe, linear DSWP; issue #14) ------
issue_time: {units: s, long_name: forecast issue time (newest probe sample used)}
horizon: {units: s, long_name: forecast horizon after the issue time}
probe_elevation: {units: m, long_name: wave elevation at the virtual upstream probe, standard_name: sea_surface_elevation}
Hs_probe: {units: m, long_name: designed Hs at the probe (block weights advected at the peak group velocity)}
forecast_elevation: {units: m, long_name: predicted wave elevation at the platform centre (linear DSWP)}
forecast_valid: {units: "1", long_name: forecast inside the predictable zone with a full probe window}
forecast_time: {units: s, long_name: time of the predicted elevation (issue time + horizon)}
true_elevation: {units: m, long_name: true wave elevation at the platform centre at the forecast time}
forecast_error: {units: m, long_name: predicted minus true wave elevation at the platform centre}
forecast_nrms_error: {units: "1", long_name: RMS forecast error over issue times / std of the true elevation}
block_nrms_error: {units: "1", long_name: RMS error of the uncut forecast over a block's issue times / std of the true elevation}
zone_min: {units: s, long_name: "shortest horizon of a block's predictable zone, L / c_g,min - T"}
zone_max: {units: s, long_name: "longest horizon of a block's predictable zone, L / c_g,max"}
forecast_valid_horizon: {units: s, long_name: "valid forecast horizon the FSSC-dswp used at the instant (0 = none)"}
weighted_ratio: {units: "1", long_name: energy-weighted bin-area ratio of a comparison (Table 7 cell)}
wavenumber: {units: rad m-1, long_name: wavenumber of linear waves (finite depth)}
phase_velocity: {units: m s-1, long_name: phase velocity of linear waves (finite depth)}
group_velocity: {units: m s-1, long_name: group velocity of linear waves (finite depth)}
