# A periodic free flight (section 3), found in two trims (docs/periodic.md):
#   python -m taichi_flap trim scenes/tumble.yaml   (then free_flight.yaml; held trim, one periodic round)
#   python -m taichi_flap trim scenes/periodic_flight_stage1.yaml   (its best; this scene)
# The second trim's J = 1.176e-04 after 26 evaluations;
# residuals after one period (end - start): dz = -0.085 mm, d pitch = -0.009 deg, d xd = 0.0000 m/s,
# d zd = -0.0014 m/s, d pitch rate = -1.83 deg/s; mean forward speed 1.092 m/s.
# The warm-up flies thorax.warmup_path, the path of the search's last round, so the
# wake at the release is the periodic flight's own (docs/periodic.md).
name: periodic_flight
model: butterfly
preset: parantica_sita
mode: free
fluid: {density: 1.225, speed: 0.0}
wing:
  panels: {chordwise: 4, spanwise: 10}
kinematics:
  period: 0.096
  joints:
    beta:
      mean: 17.842762288604895
      cos: [75.14528833239902, 2.709, -0.681, 0.252, -0.095]
      sin: [16.972, -5.493, -0.559, -0.193, -0.211]
    th_a:
      mean: -26.924213104032525
      cos: [-60.0]
    eta:
      mean: 0.0
      cos: [4.958664389493478, 2.0]
    th:
      mean: -1.2000937264929767
      cos: [10.4381941324721]
      sin: [-11.498721520707239]
thorax:
  x: 0.0
  z: 0.0
  pitch_deg: 39.37647720880129
  xd: 1.4552046723746908
  zd: -0.3749590811497523
  pitch_rate_deg: -421.370957559669
  warmup_path:
    start: {x: 0.0, z: 0.0, pitch_deg: 39.39714677735195}
    x:
      rate: 1.0849874133013473
      cos: [-0.002124283288409653, -0.0004413005705852993, 0.00012952698571369383, 1.4427718552689989e-05,
        1.0270206825252686e-06, -1.8709027769457486e-06, -2.158325647131308e-06, 8.495562987060882e-07,
        9.5868621768896e-07, 4.5603466275290716e-07, 1.2728300175308108e-07, 9.095808137926287e-08]
      sin: [0.006790797948844749, -0.000377826616278361, -0.000170771129605416, 1.957820810539977e-05,
        -8.982089101393472e-06, -1.5973220247043678e-06, 2.4700732547103723e-06, 1.0160430173587468e-06,
        9.296722985131025e-08, -2.5978892585581503e-08, 3.474724079086198e-08, 3.979323769556417e-08]
    z:
      rate: -0.0001493544452153256
      cos: [-0.0005222616890239054, -0.00035890881322857716, -1.8205715976673463e-05, 4.111160108775039e-05,
        2.5624778826160873e-06, -2.2346339971706878e-07, 5.24147407523201e-06, 5.6640674174890743e-08,
        -5.349122540111957e-07, 9.634867717148356e-08, 2.34593269506953e-07, 9.675593541268045e-08]
      sin: [-0.007986014770850385, 0.0007316586436253492, 0.000254464996828903, 5.900678589631392e-06,
        7.056368877135843e-06, -4.9140387590085775e-06, -2.307694039292232e-06, 6.970353465583392e-07,
        3.2871585664775528e-09, -1.3223333577321952e-07, 7.452761923575525e-08, 9.700473413941296e-08]
    pitch_deg:
      rate: -0.3053611886735782
      cos: [-4.058380948836023, -0.9044965332393593, -0.8360669543044736, 0.09508831370638497, -0.02212240172704025,
        -0.060178587962926064, -0.007680849134567269, -0.0008521523819421746, -0.004108553135472435,
        -0.005061940690390477, -0.002839023354257099, -0.001011067797856078]
      sin: [-5.203903475728798, 1.13919480880153, -1.0342515665357346, -0.23299812836825265, 0.08130775924296163,
        0.030255422907717704, -0.006749237568161349, -0.007149411524789181, -0.00011091871907125745,
        0.0010304230725889563, -0.0012041952479331464, -0.0012240003316593565]
# Resolution: the paper's (T/1000, a row every T/20), at which this orbit was trimmed. It is
# not converged in the shedding: with a row every T/100 (the free flights' measured
# resolution, docs/converge.md) the same parameters give a first-period pitch 6.6 deg lower
# (32.8 against 39.4 deg for periodic_flight), so the orbit must be searched again there.
time: {steps_per_period: 1000, periods: 10, warmup_periods: 2}
wake: {shed_per_period: 20, periods: 2}
search:
  joints:
    th.mean: [-20.0, 30.0]
  thorax:
    pitch_deg: [-40.0, 80.0]
    xd: [0.2, 3.0]
    zd: [-1.5, 1.5]
    pitch_rate_deg: [-3000.0, 3000.0]
  evaluations: 60
  rounds: 3
  held_trim: false
