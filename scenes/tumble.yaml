# The untrimmed free flight, the hardest regime this project flies: it pitches up and over,
# and in its second period the trailing edge moves edge-first through the air at about 3 m/s
# (the nascent row of the shed line would fold over the wing without the guard of
# kernels/geometry.py's shed_line_loop). Its energy balance closes to 1.4e-4 of the gross work
# over the two periods (summary.json's energy; tests/test_wake.py flies it at T/200).
# Free flight (section 3.2): the searched joint trajectories are not published; these are
# reconstructions: beta peaking near 90 deg with its bottom near -60 deg (the same 57 %
# downstroke), th_a from +60 to -60 deg out of phase with beta, feathering from -10 to +20 deg
# in phase with beta (with the tethered phase the root's trailing edge would swing through
# the half model's mirror plane at the bottom of this larger stroke).
# The thorax starts level-ish at 1 m/s; two warm-up periods with the thorax moving at that
# velocity form the wake, then it is released. This scene is not trimmed (its trimmed orbit
# is scenes/periodic_flight.yaml, found from this scene by `trim`, docs/periodic.md; the main
# scene, scenes/free_flight.yaml, is the orbit `trim scenes/tumble.yaml` finds in one command), and the paper
# finds the flight unstable: with the butterfly's default load
# model (the pressure jump along each panel's normal) it pitches up and over, from +20 deg to
# about +104 deg over the first period and through a somersault in the second; with
# `loads: kutta_joukowski` it pitches down to about -76 deg over the first.
name: tumble
model: butterfly
preset: parantica_sita
mode: free
fluid: {density: 1.225, speed: 0.0}
wing:
  panels: {chordwise: 4, spanwise: 10}
kinematics:
  period: 0.096
  joints:
    beta: {mean: 15.0, cos: [72.791, 2.709, -0.681, 0.252, -0.095],
           sin: [16.972, -5.493, -0.559, -0.193, -0.211]}
    th_a: {mean: 0.0, cos: [-60.0]}
    eta: {mean: 0.0, cos: [0.0, 2.0]}
    th: {mean: 5.0, cos: [15.0]}
thorax: {x: 0.0, z: 0.0, pitch_deg: 20.0, xd: 1.0, zd: 0.0}
# Resolution, measured (docs/converge.md, "The shipped resolution"): T/1000 steps and a row
# shed every T/100; the pitch after the first period then moves by 0.3 deg at T/2000, but
# by 2.8 deg with a row every T/200 (0.6 deg for the torsion wing): this untrimmed flight's
# pitch-up is the most sensitive regime there is. The paper's resolution:
# wake.shed_per_period: 20 (8.4 deg from T/100 here).
time: {steps_per_period: 1000, periods: 2, warmup_periods: 2}
wake: {shed_per_period: 100, periods: 2}
# What the run saves besides its time series (docs/scenes.md, "output"): the vortex system
# every T/20 (snapshots/, with ParaView files: open snapshots.pvd), the flow field like
# Fig. 6 at the start and in the middle of the first downstroke (7 slices through the depth
# y = -0.12 .. 0 m, the image side of the solved left wing; fields/), and a video of the
# wake every T/40 (wake.mp4; it needs a Vulkan device, see the README)
output:
  snapshots: {every: 0.0048}
  field: {plane: xz, y: [-0.12, 0.0], slices: 7, spacing: 0.004, times: [0.0, 0.024]}
  video: {fps: 30, every: 0.0024, size: [1280, 720]}
  vtk: true
# The periodic-orbit search of section 3.1 (`python -m taichi_flap trim`, docs/periodic.md):
# the abdomen's mean, the stroke's and the feathering's means and amplitudes, the feathering's
# phase and the lead-lag in phase with the stroke (which tilts the stroke plane: thrust),
# and the initial thorax state (x and z are cyclic), within these bounds (deg, m/s, deg/s)
search:
  joints: {th_a.mean: [-40.0, 40.0], beta.mean: [-10.0, 40.0], beta.cos1: [55.0, 85.0],
           th.mean: [-20.0, 30.0], th.cos1: [0.0, 40.0], th.sin1: [-30.0, 30.0],
           eta.cos1: [-20.0, 20.0]}
  thorax: {pitch_deg: [-40.0, 80.0], xd: [0.2, 3.0], zd: [-1.5, 1.5],
           pitch_rate_deg: [-3000.0, 3000.0]}
  # each stage of a round (the initial state alone, then every parameter) at most
  evaluations: 100
  rounds: 3
