# V7 (docs/physics.md §4): a sphere resting on the floor at its static overlap (z = R - 5.840e-7 m) is launched
# sliding at v0 = 0.1 m/s without spin; mu = 0.3, no rolling friction. Slipping ends at
# t* = 2 v0/(7 mu g) = 9.71e-3 s; then it rolls at (5/7) v0. Sampled every 1e-4 s.
time: {duration: 0.03}
particles:
  material: {sliding_friction: 0.3, rolling_friction: 0}
  list:
    - {position: [0, 0, 0.000999415984], velocity: [0.1, 0, 0]}
container: {floor: true}
contact:
  rolling: {model: none}
output: {sample_interval: 1.0e-4}
