# V2 (docs/physics.md §4): the V1 collision with the viscoelastic damping A = 2e-5 s (prefactor 3/2). The
# restitution coefficient at 1 m/s is the Mueller-Poeschel value 0.611; the tests change the speed with
# --set particles.list.N.velocity=[...]. dt = 2e-6 s resolves the contact with >= 80 steps up to 3 m/s.
time: {step: 2.0e-6, duration: 6.0e-4}
gravity: [0, 0, 0]
particles:
  material: {sliding_friction: 0, rolling_friction: 0}
  list:
    - {position: [-0.001001, 0, 0], velocity: [0.5, 0, 0]}
    - {position: [0.001001, 0, 0], velocity: [-0.5, 0, 0]}
container: {floor: false}
contact:
  normal: {model: viscoelastic, dissipation_time: 2.0e-5, damping_prefactor: 1.5}
  rolling: {model: none}
check: {impact_speed: 3.0}
