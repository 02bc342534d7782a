# Bad unless time.allow_unstable is true: 2e-4 s is above the stability limit (8.3e-5 s at 1 m/s for the
# paper's material with its damping, docs/physics.md §3).
time: {step: 2.0e-4, duration: 0.001}
particles:
  list:
    - {position: [0, 0, 0.005]}
