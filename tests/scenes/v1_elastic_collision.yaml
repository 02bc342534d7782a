# V1 (docs/physics.md §4): head-on collision of two equal spheres at 1 m/s relative speed, no gravity, no walls,
# no damping, no friction. Elastic Hertz contact time t_c = 2.04e-4 s; dt = 2e-6 s ~ t_c/100.
# Every step is sampled so that the test can time the contact from /samples.
time: {step: 2.0e-6, duration: 3.0e-4}
gravity: [0, 0, 0]
particles:
  material: {sliding_friction: 0, rolling_friction: 0}
  list:
    - {position: [-0.001001, 0, 0], velocity: [0.5, 0, 0]}
    - {position: [0.001001, 0, 0], velocity: [-0.5, 0, 0]}
container: {floor: false}
contact:
  normal: {dissipation_time: 0}
  rolling: {model: none}
output: {sample_interval: 2.0e-6}
