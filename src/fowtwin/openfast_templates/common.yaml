# Overrides applied to every fowtwin OpenFAST case (both fidelities), as openfast_io fst_vt
# entries: {module: {key: value}}. Values computed per case (TMax, DT, DT_Out, wave file, TMD
# K/C, ballast) are set in fowtwin.engines.openfast_deck, not here.
Fst:
  ModCoupling: 3        # tight coupling, automatic Jacobian updates: loose coupling (1) with any
                        # SStC sinks the platform in v5.0.0 (openfast-interface note, section 5)
  MaxConvIter: 20       # corrector iterations allowed per step with ModCoupling 3
  TStart: 0.0           # output from t = 0 [s]
  SumPrint: true        # <root>.sum with the output channel table, kept for diagnosis
  SttsTime: 10.0        # progress line every 10 s of simulated time [s]
  ChkptTime: 99999.0    # no checkpoint files [s]
  Echo: false
ElastoDyn:
  DT: '"default"'       # ElastoDyn integrates at the glue DT
HydroDyn:
  RdtnDT: '"DEFAULT"'   # must follow DT with RdtnMod = 1 (a differing number is fatal)
DISCON_in:
  LoggingLevel: 0       # no .RO.dbg/.dbg2 files (~110 MB per 600 s at level 2)
