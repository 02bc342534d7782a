# Bad: a number is expected.
time: {step: small}
