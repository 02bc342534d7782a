# Bad unless time.allow_unstable is true: 2e-4 s is above the stability limit (5.95e-5 s at 1 m/s for the
# paper's material, its sticking tangential mode with the rotation counted, docs/physics.md §3).
time: {step: 2.0e-4, duration: 0.001}
particles:
  list:
    - {position: [0, 0, 0.005]}
