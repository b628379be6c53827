# Sums per period of the far wake's velocity at the wing (the rows older than 0.4 T),
# extrapolated linearly in between (engine/lattice.py's multi-rate sum): 50, 100 and 200 (the shipped
# tethered scene's default: the whole wake every step at T/200). h = 200 / sums.
# Run: python -m taichi_flap converge scenes/convergence/far_sums.yaml
study:
  scene: ../tethered.yaml
  vary:
    wake.far_sums_per_period: [50, 100, 200]
  metrics: [mean_L, mean_D, mean_M, peak_L, peak_L_phase, loads.L.min, loads.D.max]
