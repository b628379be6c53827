# The wind-tunnel experiment of section 2.5: Parantica sita tethered on a force sensor at
# x = z = 0, thorax pitch 28.1 deg, mainstream 1.54 m/s. The measured joint angles are not
# published; these trajectories are reconstructions of the paper's description:
# - beta: a cosine-like stroke from 60 deg (t = 0) down to -20 deg at the stroke reversal
#   t = 0.055 s (downstroke 57 % of T = 0.096 s) and back; a 5-harmonic Fourier fit of a
#   cosine whose phase runs uniformly over each half stroke (butterfly.warped_cosine);
# - th_a: sinusoidal, out of phase with beta (abdomen up when the wings are down), +-30 deg;
# - eta: at twice the flapping frequency, +-2 deg (more swings the root trailing edge
#   through the half model's mirror plane);
# - th: between -10 and +20 deg, pronated (leading edge down) in the downstroke.
name: tethered
model: butterfly
preset: parantica_sita
mode: tethered
fluid: {density: 1.225, speed: 1.54, kinematic_viscosity: 1.5e-5}
wing:
  panels: {chordwise: 4, spanwise: 10}
kinematics:
  period: 0.096
  joints:                               # degrees: mean + sum(cos_k cos(k w t) + sin_k sin(k w t))
    beta: {mean: 20.0, cos: [38.822, 1.445, -0.363, 0.134, -0.051],
           sin: [9.052, -2.930, -0.298, -0.103, -0.112]}
    th_a: {mean: 0.0, cos: [-30.0]}
    eta: {mean: 0.0, cos: [0.0, 2.0]}
    th: {mean: 5.0, sin: [-15.0]}
thorax: {x: 0.0, z: 0.0, pitch_deg: 28.1}
# Resolution, measured (docs/converge.md, "The shipped resolution"): T/200 steps, a row shed
# every T/50 (the wake rolled up and its far rows summed at the wing every step, their
# default); mean and peak L, D and M are then within 0.5 % of the finest levels (T/2000; a
# row every step).
# The paper's resolution: time.steps_per_period: 1000 with wake.shed_per_period: 20.
time: {steps_per_period: 200, periods: 1, warmup_periods: 2}
wake: {shed_per_period: 50, periods: 2}
