# Katz & Plotkin (2001), Program 16 case: impulsive start of a rectangular wing of aspect
# ratio 8 at 5 degrees, 4 x 13 panels per semispan, U dt / c = 1/16, free wake.
name: impulsive-ar8
model: wing
fluid: {density: 1.0, speed: 1.0}        # freestream along +x in m/s
wing:
  planform: {kind: rectangle, aspect_ratio: 8.0, chord: 1.0}
  panels: {chordwise: 4, spanwise: 13}   # per half span when symmetric
  symmetric: true
motion:
  kind: impulsive                        # steady | impulsive | heave | pitch | flap
  alpha_deg: 5.0
time: {dt: 0.0625, duration: 10.0}       # seconds
wake: {free: true, shed_every: 1}        # shed once every N steps
