# A map key that is not a scalar (a flow list): refused as an unknown key named by its text, not a crash.
? [a]
: 2
