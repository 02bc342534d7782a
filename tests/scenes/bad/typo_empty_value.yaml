# Typos whose value is empty (null) are unknown keys all the same.
time:
  step: 1.0e-5
  duraton:
particles:
  materail:
