# No wind: the reference study is a wave-basin test of wave-induced response. AeroDyn and
# InflowWind are switched off and the rotor is parked as in a basin: generator DOF off at
# rotor speed 0, no pitch or torque control acting. ServoDyn keeps calling the controller
# DLL (ROSCO) because the hull TMDs take their K/C commands from it (StC_CMODE = 5).
Fst:
  CompInflow: 0
  CompAero: 0
ElastoDyn:
  GenDOF: false
  RotSpeed: 0.0
ServoDyn:
  PCMode: 0
  VSContrl: 0
