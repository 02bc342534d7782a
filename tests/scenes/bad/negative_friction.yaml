# Bad: mu must be >= 0.
particles:
  material: {sliding_friction: -0.3}
