# The untrimmed flight (scenes/tumble.yaml) with the passive torsion wing of section 5.3
# (scenes/free_flight_torsion.yaml until issue 28, when the main scene became the periodic
# flight and free_flight_torsion its torsion counterpart): the feathering joint is a
# spring-damper (K = 6.0e-4 N m/rad, zeta = 0.7) about theta_d, driven by the rigid model's
# feathering torque over its first recorded period (`feedforward: rigid`: that rigid run is
# computed first), repeated every period. Undisturbed, it would fly the rigid model's path;
# the spring acts only on departures from it. Here the wing is disturbed instead: held 5 deg
# off theta_d through the warm-up and released, it returns to it over about 0.1 T (the
# decay time in air is 8.6 ms), and the thorax's path departs from the rigid one by what
# that disturbance did. One recorded period only: in the second this untrimmed flight
# somersaults, the lattice's loads turn erratic (the rigid run's air power jumps a
# hundredfold from step to step there) and the strongly coupled step refuses to converge on
# them (docs/butterfly.md). The tests fly it (resume, the feedforward's run) and
# docs/converge.md measured its resolution.
# Free flight (section 3.2): the searched joint trajectories are not published; these are
# reconstructions: beta peaking near 90 deg with its bottom near -60 deg (the same 57 %
# downstroke), th_a from +60 to -60 deg out of phase with beta, feathering from -10 to +20 deg
# in phase with beta (with the tethered phase the root's trailing edge would swing through
# the half model's mirror plane at the bottom of this larger stroke).
# The thorax starts level-ish at 1 m/s; two warm-up periods with the thorax moving at that
# velocity form the wake, then it is released. Without a periodic-orbit search the model is
# not trimmed, and the paper finds its flight unstable: with the butterfly's default load
# model (the pressure jump along each panel's normal) it pitches up and over, from +20 deg to
# about +113 deg over the first period and through a somersault in the second; with
# `loads: kutta_joukowski` it pitches down to about -78 deg over the first.
name: tumble_torsion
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
time: {steps_per_period: 1000, periods: 1, warmup_periods: 2}
wake: {shed_per_period: 100, periods: 2}
torsion:
  stiffness: 6.0e-4
  damping_ratio: 0.7
  feedforward: rigid
  initial_offset_deg: 5.0
