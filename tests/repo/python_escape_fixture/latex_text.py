"""A LaTeX f-string with an invalid escape (the check must name it)."""
x = 2
s = f"{x}\,$d$"
