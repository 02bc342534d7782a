# Bad: E must be > 0.
particles:
  material: {youngs_modulus: 0}
