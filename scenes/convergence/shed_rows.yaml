# Rows shed per period, 10 to 200 (the paper: 20, every T/20; the shipped tethered scene: 50),
# on the tethered butterfly at its other shipped settings (T/200, 10 x 4 panels, a two-period
# wake, the wake rolled up and its far rows summed every step). h = 200 / rows. Run: python -m taichi_flap converge scenes/convergence/shed_rows.yaml
study:
  scene: ../tethered.yaml
  vary:
    wake.shed_per_period: [10, 20, 50, 100, 200]
  metrics: [mean_L, mean_D, mean_M, peak_L, peak_L_phase, loads.L.min, loads.D.max]
