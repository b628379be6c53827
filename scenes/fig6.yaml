# The paper's Fig. 6 case: the wind-tunnel butterfly of section 2.5 (scenes/tethered.yaml's
# reconstructed joint trajectories, tethered on the sensor at x = z = 0) in a mainstream of
# V = 1.0 m/s with the thorax at theta_t = -10 deg, and the flow field at the beginning of
# the downstroke: t = 0 of the recorded period, where beta is at its top (60 deg) and turns
# down. The figure, fields/field_0.000000.png, is one panel a slice through the depth y =
# -0.12 .. 0 m (the paper overlays arrows over that range: the image side of the solved left
# wing), of the induced velocity, i.e. relative to the mainstream, as Fig. 6 plots it.
# The paper's picture beside a smoke-wire photograph is qualitative: it shows the wing's
# starting vortex and the previous strokes' vortices shed behind the wing; nothing is fitted
# to it. `python -m taichi_flap field runs/fig6 --slice -0.04` redraws one slice.
# Resolution: scenes/tethered.yaml's (T/200 steps, a row every T/50, docs/converge.md).
name: fig6
model: butterfly
preset: parantica_sita
mode: tethered
fluid: {density: 1.225, speed: 1.0, kinematic_viscosity: 1.5e-5}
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
thorax: {x: 0.0, z: 0.0, pitch_deg: -10.0}
time: {steps_per_period: 200, periods: 1, warmup_periods: 2}
wake: {shed_per_period: 50, periods: 2}
output:
  field:
    plane: xz
    y: [-0.12, 0.0]
    slices: 4
    spacing: 0.004
    times: [0.0]
