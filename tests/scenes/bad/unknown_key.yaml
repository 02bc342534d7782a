# Bad: a misspelt key (materail) must be rejected, not ignored.
particles:
  materail: {youngs_modulus: 1.0e7}
