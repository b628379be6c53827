# Steps per period 200 (the shipped tethered scene's), 400, 1000 (the paper's T/1000) and
# 2000, with the roll-up and the far wake's sums every step to every fifth step and a row shed
# every T/50 (50 divides every step count). h = 2000 / steps.
# Run: python -m taichi_flap converge scenes/convergence/steps.yaml
study:
  scene: ../tethered.yaml
  vary:
    time.steps_per_period: [200, 400, 1000, 2000]
    wake.rollups_per_period: [200, 200, 200, 400]
    wake.far_sums_per_period: [200, 200, 200, 400]
  metrics: [mean_L, mean_D, mean_M, peak_L, peak_L_phase, loads.L.min, loads.D.max]
