# The start of the periodic-orbit search's second trim (docs/periodic.md): the best flight of
# the first periodic round of `python -m taichi_flap trim scenes/tumble.yaml` (then free_flight.yaml) (one round
# of every parameter at once, before the rounds had two stages; after its
# held trim of the mean forces; J = 0.199, the pitch 17 deg off after a period), with the
# warm-up path that flight flew. Its search frees only the initial state and the feathering's
# mean, from there: `python -m taichi_flap trim scenes/periodic_flight_stage1.yaml` gives
# scenes/periodic_flight.yaml. Runs two periods.
name: periodic_flight_stage1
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
      mean: 0.14645171040509553
      cos: [10.4381941324721]
      sin: [-11.498721520707239]
thorax:
  x: 0.0
  z: 0.0
  pitch_deg: 37.75073021765036
  xd: 1.20037774029639
  zd: -0.19567638767049633
  pitch_rate_deg: -210.87847889074555
  warmup_path:
    start: {x: 0.0, z: 0.0, pitch_deg: 37.75073021592493}
    x:
      rate: 0.7910240664583333
      cos: [-0.0017765963157565757, -0.00031760208612480054, 0.00013369097605687297, -2.3633965844415693e-06,
        -7.366097555969365e-06, -4.280935556419547e-06, -3.2513869804629252e-06, 1.5875252693254812e-07,
        6.821598709930208e-08, -2.3999702021623123e-07, -3.866155937897053e-07, -3.3219240492811057e-07]
      sin: [0.007859497706658676, -0.00046811584655937275, -0.00022518158209657824, 9.162464659945224e-07,
        -1.3654469784826939e-05, -7.530744720263665e-07, 2.0032985889241946e-06, -7.42806121420841e-08,
        -3.509881692714342e-07, -3.199292589989927e-07, -2.7736352326424115e-07, -1.4353488931133314e-07]
    z:
      rate: 0.03817505635416667
      cos: [-0.0016462532155537741, -0.0004710164729358241, -1.887401946708945e-05, 1.449919341495167e-05,
        -9.240919938945307e-06, -1.03653681121289e-05, -4.087249327084066e-06, -5.642715412282629e-06,
        -4.681803758780821e-06, -3.5061629490012648e-06, -2.8861037817688783e-06, -2.4884057922041523e-06]
      sin: [-0.00612642726590708, 0.0005886080187977113, 0.00024601266665104577, 8.859432767566088e-06,
        2.843268230717161e-06, -2.8159469024657374e-06, -1.3151980678431955e-06, 9.022272971589344e-07,
        2.824776056114016e-07, 1.1917480835592626e-07, 2.2522598953168316e-07, 1.5674716395868198e-07]
    pitch_deg:
      rate: 177.71290739254417
      cos: [-6.6154654856668635, -0.6742610450511564, -0.8156092362090854, 0.01917522107442924, -0.03973030030644923,
        -0.06260550334848652, -0.013899934993690657, -0.008386989531781028, -0.009944690563197961,
        -0.007747914431717596, -0.005270423478747956, -0.003965081379659192]
      sin: [-4.070463910952717, 0.17708341057801189, -0.9089044553722185, -0.11284343862326245, 0.07070254250163303,
        0.01861533829291674, -0.0024871484247095026, -0.003708332904742423, -0.00040324366340158975,
        0.00036081963718413875, -0.0009798720927797155, -0.0005703240651857525]
# Resolution: the paper's (T/1000, a row every T/20), at which this orbit was trimmed. It is
# not converged in the shedding: with a row every T/100 (the free flights' measured
# resolution, docs/converge.md) the same parameters give a first-period pitch 6.6 deg lower
# (32.8 against 39.4 deg for periodic_flight), so the orbit must be searched again there.
time: {steps_per_period: 1000, periods: 2, warmup_periods: 2}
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
