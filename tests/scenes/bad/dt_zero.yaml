# Bad: the time step must be > 0.
time: {step: 0, duration: 0.1}
