# A small demonstration silo: 3,000 spheres of d = 2 mm poured in 6 batches into a cylinder of D = 8 d.
# It shows the Janssen effect (the bottom stress falls below the hydrostatic value rho_b g H) in about ten
# seconds on two cores with AVX-512 (make demo: 8 s of simulation, 2026-12-24), longer on older machines.
# Keys: docs/scene.md.
seed: 7
time: {step: 1.69e-5}
particles:
  density: 2500
  diameter: 2.0e-3
  material: {youngs_modulus: 1.0e7, poisson_ratio: 0.29, sliding_friction: 0.3, rolling_friction: 3.0e-6}
container: {floor: true, side: cylinder, diameter: 0.016}
contact:
  normal: {model: viscoelastic, dissipation_time: 2.0e-5}
  tangential: {model: mindlin_deresiewicz}
  rolling: {model: own_omega}
feeding:
  particles: 3000
  batches: 6
  settle: {max_time: 1.0}
