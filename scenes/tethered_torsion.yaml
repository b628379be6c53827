# The tethered run of tethered.yaml with the passive torsion wing of section 5.2: the
# feathering joint is a spring (K = 6.0e-4 N m/rad, measured, sec. 5.1) and a damper (zeta =
# 0.7 in vacuum) about the desired theta_d. With `feedforward: inertial` the joint supplies
# the torque that would make the wing follow theta_d in vacuum, so what twists it is the
# air: a reader should see theta lag theta_d by a few degrees (about 4 deg at most), the wing
# pitched leading edge down by the lift in the downstroke, and the loads within a few per
# cent of the rigid run's. (With `feedforward: rigid` a tethered run is the rigid run.) The
# first steps of the recording hold the release transient: the spring is relaxed when the
# joint is let go at t = 0; it decays like exp(-t / 8.6 ms), hence two recorded periods.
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
name: tethered_torsion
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
time: {steps_per_period: 200, periods: 2, warmup_periods: 2}
wake: {shed_per_period: 50, periods: 2}
torsion:
  stiffness: 6.0e-4          # K, N m/rad (sec. 5.1)
  damping_ratio: 0.7         # zeta, of the wing alone
  feedforward: inertial      # rigid | inertial | none, or {from: RUN_DIR}
  initial_offset_deg: 0.0    # theta - theta_d when the joint is released
