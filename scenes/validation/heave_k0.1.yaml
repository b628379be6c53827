# A heaving rectangular wing of aspect ratio 60 against Theodorsen's 2D theory at reduced
# frequency k = omega c / 2U = 0.1: heave h = 0.02 c sin(omega t), three periods of 40 steps,
# 4 chordwise x 16 cosine-spaced spanwise panels per semispan, prescribed (planar) wake.
name: heave-k0.1
model: wing
fluid: {density: 1.0, speed: 1.0}
wing:
  planform: {kind: rectangle, aspect_ratio: 60.0, chord: 1.0}
  panels: {chordwise: 4, spanwise: 16, spacing: cosine}
  symmetric: true
motion: {kind: heave, amplitude: 0.02, reduced_frequency: 0.1}
time: {dt: 0.7853981633974483, duration: 94.640479}
wake: {free: false}
