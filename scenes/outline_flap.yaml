# A butterfly-sized wing given by its outline (right half, [y, x] points in m from the root
# leading edge; x aft): a rounded, swept planform of 49 mm semispan, flapping +-40 degrees at
# 10.4 Hz in a 1.54 m/s stream (the paper's tethered conditions), cosine spanwise spacing.
# Each flapping period is 48 steps; a wake row is shed every 2 steps and kept for 2 periods.
name: outline-flap
model: wing
fluid: {density: 1.225, speed: 1.54}
wing:
  planform:
    kind: outline
    leading_edge:  [[0.0, 0.0], [0.015, -0.004], [0.030, -0.004], [0.042, 0.000], [0.049, 0.006]]
    trailing_edge: [[0.0, 0.032], [0.015, 0.036], [0.030, 0.032], [0.042, 0.024], [0.049, 0.014]]
  panels: {chordwise: 4, spanwise: 10, spacing: cosine}
  symmetric: true
motion: {kind: flap, alpha_deg: 10.0, amplitude_deg: 40.0, frequency: 10.4}
time: {dt: 0.002003205128, duration: 0.2884615}     # 48 steps a period, 3 periods
wake: {free: true, shed_every: 2, periods: 2.0}
