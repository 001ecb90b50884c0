# The "simplified" fidelity of the reference study ("Simplified Time-Domain OpenFAST model"):
# a larger time step (engine.openfast.simplified.dt), fewer outputs (only fowtwin's channels)
# and the degrees of freedom that are not of interest switched off. Heave stays on here (the
# paper also drops heave, but the vertical hull TMDs act through heave); surge and pitch
# stay on, and GenDOF stays as the deck has it (off when waves_only.yaml parks the rotor).
# Verified to run with WaveMod 5, MoorDyn and ROSCO (openfast-interface note, section 2). Applied after common.yaml for fidelity "simplified" only.
ElastoDyn:
  FlapDOF1: false
  FlapDOF2: false
  EdgeDOF: false
  PitchDOF: false
  TeetDOF: false
  DrTrDOF: false
  YawDOF: false
  TwFADOF1: false
  TwFADOF2: false
  TwSSDOF1: false
  TwSSDOF2: false
  PtfmSwDOF: false
  PtfmRDOF: false
  PtfmYDOF: false
  PtfmSgDOF: true
  PtfmHvDOF: true
  PtfmPDOF: true
