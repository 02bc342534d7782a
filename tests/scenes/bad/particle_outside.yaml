# Bad: the second particle lies outside the cylinder (radius 10 mm).
container: {floor: true, side: cylinder, diameter: 0.02}
particles:
  list:
    - {position: [0, 0, 0.005]}
    - {position: [0.0125, 0, 0.005]}
