# Sums per period of the far wake's velocity at the wing (the rows older than 0.4 T),
# extrapolated linearly in between (aero.py's multi-rate sum): 100, 200 (the default, every
# fifth step), 500 and 1000 (the whole wake every step). h = 1000 / sums.
# Run: python -m taichi_flap converge scenes/convergence/far_sums.yaml
study:
  scene: ../tethered.yaml
  vary:
    wake.far_sums_per_period: [100, 200, 500, 1000]
  metrics: [mean_L, mean_D, mean_M, peak_L, peak_L_phase, loads.L.min, loads.D.max]
