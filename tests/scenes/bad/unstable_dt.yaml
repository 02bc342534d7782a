# Bad unless time.allow_unstable is true: 2e-4 s is above the stability limit (~1.2e-4 s at 1 m/s for the
# paper's material).
time: {step: 2.0e-4, duration: 0.001}
particles:
  list:
    - {position: [0, 0, 0.005]}
