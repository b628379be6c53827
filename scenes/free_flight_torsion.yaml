# The main scene's periodic flight (scenes/free_flight.yaml: the same desired joints, initial
# state, warm-up, resolution and eight periods) with the passive torsion wing of section 5.3:
# the feathering joint is the measured spring-damper (K = 6.0e-4 N m/rad, zeta = 0.7) about
# theta_d, driven by the rigid wing's feathering torque over its first recorded period
# (`feedforward: rigid`: that rigid period is flown first), repeated every period. Undisturbed
# it would fly the rigid orbit; the spring acts on the departures from it, which is the
# paper's Fig. 15 experiment: compare the two runs with
#   python -m taichi_flap compare runs/free_flight runs/free_flight_torsion -o fig15.png
# Its free_flight.png adds the twist theta - theta_d to the rigid run's panels. Strongly
# coupled (docs/butterfly.md): its flight loop takes 1.7-1.9 times the rigid run's
# (tools/readme_numbers.py).
name: free_flight_torsion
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
      mean: 17.581887969858332
      cos: [70.82156938827424, 2.709, -0.681, 0.252, -0.095]
      sin: [16.972, -5.493, -0.559, -0.193, -0.211]
    th_a:
      mean: -9.758685478760366
      cos: [-60.0]
    eta:
      mean: 0.0
      cos: [7.209009470554637, 2.0]
    th:
      mean: 2.1045530416381943
      cos: [11.135952591558098]
      sin: [-13.187660206708195]
thorax:
  x: 0.0
  z: 0.0
  pitch_deg: 30.547341943585337
  xd: 1.3685467693438953
  zd: -0.3821816305682324
  pitch_rate_deg: -521.7897932633191
  warmup_path:
    start: {x: 0.0, z: 0.0, pitch_deg: 30.263137028403975}
    x:
      rate: 1.0327588633868738
      cos: [-0.0014461661274951805, -0.0005569853188349345, 9.873024306386691e-05, 8.99508107334401e-06,
        -3.1572120683351038e-06, -4.6972822504906357e-07, -7.628705016577502e-07, 4.088940630268259e-07,
        4.050202661464803e-07, 2.8329265127579983e-07, 1.007033002619785e-07, 3.592585962703398e-08]
      sin: [0.005976463557548192, -0.0002278939088292762, -0.00016875265496301076, 2.53243388801894e-06,
        -2.083981444977071e-06, -5.200753548428412e-07, 4.4557633237391113e-07, 3.384423842212198e-07,
        1.7179134843643537e-07, -3.314984801653669e-08, -1.0945909977246677e-07, -1.7302046803509387e-08]
    z:
      rate: 0.00018375960822887528
      cos: [0.0002976689227417218, -0.00030733552132783306, -5.538276747573319e-05, 3.062185133837484e-05,
        6.485127641537312e-06, -7.187011486527432e-07, 2.526341741303778e-06, -2.5453126068613153e-07,
        -4.7343845948544846e-07, -1.5919352503017014e-07, -4.983940975684969e-08, -7.659268514076574e-08]
      sin: [-0.0077968796751857325, 0.0005627978549434519, 0.0002855401000560387, 1.3105635292732621e-05,
        -2.572367728381547e-06, -3.117655257671973e-06, -1.3212412355421226e-06, -6.650250750694692e-08,
        -1.781831844822569e-07, -3.6849090904039724e-08, 1.0010912624492857e-07, 2.3346195640517115e-08]
    pitch_deg:
      rate: 21.98344682258374
      cos: [-7.174925587353319, -0.7394572856687697, -0.6066281491877702, 0.08789879937389475, -0.005394172672009484,
        -0.042698004303564054, -0.0005417218166531948, 0.006162616986973649, -0.002060267848367432,
        -0.002392351727575892, 0.0005573312687040139, 0.00010834992468743837]
      sin: [-5.863431867009193, -0.3608718095315403, -0.5929439440871824, -0.0006716577948453833,
        0.04187251682936191, 0.012797503225424212, 0.0036597735216025826, -0.0005252362870593171,
        -0.0006235709829163293, 0.00048440048595962113, -0.0002744439284015604, -0.00018373654144008842]
time: {steps_per_period: 1000, periods: 8, warmup_periods: 2}
# The roll-up every tenth step, as scenes/free_flight.yaml (which says what it was measured
# against).
wake: {shed_per_period: 100, periods: 2, rollups_per_period: 100}
torsion: {stiffness: 6.0e-4, damping_ratio: 0.7, feedforward: rigid}
