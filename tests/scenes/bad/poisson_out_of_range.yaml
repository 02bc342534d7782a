# Bad: nu must lie in (-1, 0.5).
walls:
  material: {poisson_ratio: 0.5}
