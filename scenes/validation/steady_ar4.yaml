# Steady lift-curve slope of a flat rectangular wing of aspect ratio 4 at 5 degrees: the
# impulsive start run until CL changes by less than 1e-4 (relative) per chord travelled.
# Mesh: 4 chordwise x 16 spanwise per semispan, cosine spacing towards the tip with
# collocation at the cosine-angle midpoints; a prescribed (planar) wake, U dt / c = 1/4.
# The core radius is kept far below the narrowest tip strip (0.019 c at 16 strips).
name: steady-ar4
model: wing
fluid: {density: 1.0, speed: 1.0}
wing:
  planform: {kind: rectangle, aspect_ratio: 4.0, chord: 1.0}
  panels: {chordwise: 4, spanwise: 16, spacing: cosine}
  symmetric: true
motion: {kind: steady, alpha_deg: 5.0}
time: {dt: 0.25, duration: 200.0}     # the longest a run may take; it stops when converged
wake: {free: false, core_radius: 1.0e-4}
