# Bad: the same key twice (yaml-cpp would silently keep one).
time: {step: 1.0e-5}
time: {step: 2.0e-5}
