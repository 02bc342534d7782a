# Bad: a rolling-resistance length with contact.rolling.model none, which has no rolling resistance (the value
# was read and ignored).
particles:
  material: {rolling_friction: 6.0e-6}
contact:
  rolling: {model: none}
