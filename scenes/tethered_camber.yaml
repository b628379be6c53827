# The tethered butterfly of scenes/tethered.yaml (section 2.5) with the paper's time-varying
# camber wing (section 4.2): the two-plane airfoil of Fig. 11 (taichi_flap/engine/camber.py).
# What is reconstructed, and what is not:
# - The shapes the paper measured (Figs. 9-10, reconstructed from video by fitting the two
#   planes at each instant) are not published, nor the experiment's kinematics (Fig. 12 is
#   another experiment than Fig. 5, with a longer period and a later reversal). The camber is
#   therefore placed by phase on this scene's stroke (top at t = 0, reversal at t = 0.055 s,
#   T = 0.096 s), following sec. 4.1's description: convex upward from the start of the
#   downstroke (the peel), flat at the reversal, convex downward in the upstroke, flat again
#   at the top: butterfly.bending(15, 10, 0.096, 0.055), a 5-harmonic fit of
#   +15 deg sin(pi t / 0.055) in the downstroke and -10 deg sin(pi (t - 0.055) / 0.041) in the
#   upstroke (the amplitudes are a judgement of the figures' description, not a measurement).
# - Both planes turn by the same angle about a fold at mid-chord (a straight line from 50 % of
#   the root chord to 50 % of the tip chord), so the chord line through the two edges stays
#   parallel to the flat wing: the camber changes the shape, not the feathering. At 15 deg the
#   section's camber (its apex over the line through the edges) is 10 % of the chord.
# - The multibody model keeps the flat plate's mass and inertia (as the paper does: the camber
#   is a prescribed shape of the surface, not a motion of mass).
# Compare ratios of bending to flat (tools/fig12.py), not the paper's numbers one for one.
name: tethered-camber
model: butterfly
preset: parantica_sita
mode: tethered
fluid: {density: 1.225, speed: 1.54, kinematic_viscosity: 1.5e-5}
wing:
  panels: {chordwise: 4, spanwise: 10}
  camber:
    kind: two_plane
    fold: [0.5, 0.5]                    # chord fractions at the root and the tip
    sharpness: 3.0                      # the hyperbola's weight (1: a parabola)
    front_deg: {mean: 2.752, cos: [-2.84, 0.21, -0.014, -0.014, -0.024],
                sin: [12.18, 0.104, 0.017, -0.018, 0.011]}
    rear_deg: {mean: 2.752, cos: [-2.84, 0.21, -0.014, -0.014, -0.024],
               sin: [12.18, 0.104, 0.017, -0.018, 0.011]}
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
