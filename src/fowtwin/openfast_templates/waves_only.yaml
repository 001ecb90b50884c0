# No wind: the reference study is a wave-basin test of wave-induced response. AeroDyn and
# InflowWind are switched off; ServoDyn (ROSCO, the hull TMDs) stays on.
Fst:
  CompInflow: 0
  CompAero: 0
