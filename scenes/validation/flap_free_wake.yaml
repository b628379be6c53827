# A rectangular wing of aspect ratio 4 flapping +-30 degrees about its root chord at a reduced
# frequency k = pi f c / U = 0.5 (the paper's butterfly has 0.51), with a free wake.
name: flap-free-wake
model: wing
fluid: {density: 1.0, speed: 1.0}
wing:
  planform: {kind: rectangle, aspect_ratio: 4.0, chord: 1.0}
  panels: {chordwise: 4, spanwise: 8}
  symmetric: true
motion: {kind: flap, alpha_deg: 5.0, amplitude_deg: 30.0, frequency: 0.1591549431}
time: {dt: 0.15707963268, duration: 18.85}   # 40 steps a period, 3 periods
wake: {free: true, shed_every: 1}
