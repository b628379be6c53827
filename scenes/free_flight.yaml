# The main scene: the butterfly's periodic free flight (section 3), rigid wings, flown for 8
# periods after two warm-up periods on its own path (so that the wake at the release is the
# flight's own), at the project's shipped resolution: T/1000 steps and a wake row every T/100
# (docs/converge.md, "The shipped resolution"), the wake rolled up 100 times a period (below).
# Its joints and initial state are the orbit that one command finds from the untrimmed
# flight, scenes/tumble.yaml: `python -m taichi_flap trim scenes/tumble.yaml` (239
# evaluations, about 40 min on 2 cores; docs/periodic.md). At the trim's 200 roll-ups a
# period its state repeats after one period to dz = -0.021 mm, pitch 0.90 deg, zd = -0.0025
# m/s and pitch rate 3.0 deg/s, at a mean forward speed of 1.04 m/s. The orbit is unstable,
# as the paper finds: its body-block Floquet multiplier is 1.340, a complex pair (`python -m
# taichi_flap floquet scenes/free_flight.yaml`, then), so the small residual grows into an
# oscillation of the pitch over the periods (docs/periodic.md, "Departure").
# What the run saves besides its time series (docs/scenes.md, "output"): the vortex system
# every T/20 (snapshots/, with ParaView files: open snapshots.pvd), the flow field like
# Fig. 6 at the start and in the middle of the first downstroke (4 slices through the depth
# y = -0.12 .. 0 m, the image side of the solved left wing, a panel each; fields/; the
# paper's own Fig. 6 case is scenes/fig6.yaml), and a video of the wake every T/20
# (wake.mp4; drawn with GGUI on a Vulkan device, else with Matplotlib).
name: free_flight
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
# The roll-up (the wake's own velocity at its vertices) every tenth step, 100 times a period,
# not the default 200: the pitch after the first period moves by 0.09 deg (31.54 deg at 100,
# 31.45 at 200, 31.43 at 500; the height by under 0.3 mm) and the run takes 0.65 of the
# time (`python -m taichi_flap converge` of this flight with wake.rollups_per_period=
# 100,200,500, one period; docs/converge.md). The orbit was trimmed at 200.
wake: {shed_per_period: 100, periods: 2, rollups_per_period: 100}
output:
  snapshots: {every: 0.0048}
  field:
    plane: xz
    y: [-0.12, 0.0]
    slices: 4
    spacing: 0.004
    times: [0.0, 0.024]
  video:
    fps: 30
    every: 0.0048
    size: [1280, 720]
  vtk: true
