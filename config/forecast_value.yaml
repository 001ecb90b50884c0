# The value-of-forecast sweep (README "Wave forecast"), opt-in: merged over config/config.yaml by
#   snakemake forecast_value --configfile config/forecast_value.yaml --cores 2
# 3 probe distances x 2 fixed P3 on test 1: 6 sweep points, each a study of test 1.
sweeps:
  forecast_value:
    active: true
