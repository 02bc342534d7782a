# V4 (docs/physics.md §4): a sphere put on the floor (touching, at rest) settles with the paper's damping at
# delta = (m g / k_H,wall)^{2/3} = 5.84e-7 m and the floor carries m g. Paper material and time step.
time: {duration: 0.3}
particles:
  list:
    - {position: [0, 0, 0.001]}
container: {floor: true}
