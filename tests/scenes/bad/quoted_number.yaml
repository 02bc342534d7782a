# A number written as a quoted string: a string where a number is expected.
time: {step: "1e-5"}
