# A listed particle outside the periodic box [-L/2, L/2): refused, not wrapped.
time: {step: 1.0e-5}
container: {side: periodic, box: [0.01, 0.01]}
particles:
  list:
    - {position: [0.5, 0, 0.001]}
