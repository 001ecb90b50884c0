# SeaState: user-supplied first-order wave elevation at the platform reference point
# (WaveMod 5). WvKinFile, WaveDT, WaveTMax and the cut-off frequencies are set per case.
SeaState:
  WaveMod: 5            # 5 = externally generated wave elevation time series (<WvKinFile>.Elev)
  WaveStMod: 0          # no wave stretching (no strip-theory members in this deck)
  WaveDir: 0.0          # long-crested head seas along +X [deg]
  WaveDirMod: 0
  WvDiffQTF: false      # second-order wave kinematics: only change the Wave1Elev output here
  WvSumQTF: false       #   (NMembers = 0); second-order loads are HydroDyn's DiffQTF
  NWaveElev: 1          # one elevation output point ...
  WaveElevxi: [0.0]     # ... at the global origin (the undisplaced platform reference point) [m]
  WaveElevyi: [0.0]
  NWaveKin: 0           # no kinematics output points
