# Roll-up evaluations per period, 50 (at each shedding), 100 and 200 (the shipped tethered
# scene's default: every step at T/200), the wake moved every step in between with the
# velocity extrapolated from the last two (engine/lattice.py). h = 200 / roll-ups.
# Run: python -m taichi_flap converge scenes/convergence/rollups.yaml
study:
  scene: ../tethered.yaml
  vary:
    wake.rollups_per_period: [50, 100, 200]
  metrics: [mean_L, mean_D, mean_M, peak_L, peak_L_phase, loads.L.min, loads.D.max]
