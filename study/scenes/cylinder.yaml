# The paper's silo (An et al., Table 1): 45,000 spheres of d = 2 mm poured batch-wise into a flat-bottomed
# cylinder of D = 20 d. SI units throughout; every key is documented in docs/scene.md.
seed: 1
time:
  step: 1.69e-5            # s, Table 1 (= 0.196 Rayleigh times)
gravity: [0, 0, -9.81]     # m/s^2
particles:
  density: 2500            # kg/m^3
  diameter: 2.0e-3         # m
  material:
    youngs_modulus: 1.0e7  # Pa
    poisson_ratio: 0.29
    sliding_friction: 0.3
    rolling_friction: 3.0e-6   # m ("0.003" read as 0.003 mm, docs/physics.md §2.5)
walls:
  material:                # same material as the particles (docs/physics.md §2.6)
    youngs_modulus: 1.0e7
    poisson_ratio: 0.29
    sliding_friction: 0.3
    rolling_friction: 3.0e-6
container:
  floor: true
  side: cylinder
  diameter: 0.040          # m, D = 20 d
contact:
  normal: {model: viscoelastic, dissipation_time: 2.0e-5, damping_prefactor: 1.5}   # r_n = A = 2e-5 s
  tangential: {model: mindlin_deresiewicz, damping_ratio: 0.0}
  rolling: {model: own_omega}
feeding:
  particles: 45000
  batches: 9
  insertion_gap: 4.0e-3    # m, 2 d above the highest particle
  insertion_packing: 0.3
  initial_velocity: [0, 0, 0]
  settle:
    kinetic_energy: 1.0e-4 # per particle, in units of m g d
    force_tolerance: 1.0e-3
    window: 0.02           # s
    min_time: 0.05         # s
    max_time: 2.0          # s
measure:
  slab_height: 6.0e-3      # m, 3 d (the paper's bins)
