"""The paper's one number formatter, the Python twin of src/fit/latex.cpp (significant, rounded, plus_minus,
not_available). Both are checked against the same cases (tests/fit/number_format_cases.tsv), so a value
printed by a table script reads exactly as the same value printed by janssen-fit.

Rules: fixed notation for 1e-4 <= |x| < 1e6, the integer part grouped in threes by "{,}" from five digits on
("12{,}350"); otherwise \\ensuremath{m\\times10^{e}}; a value that is not finite is "n/a", never nan or inf.
"""
import math


def _round_half_away(x):
    """std::round: halves away from zero (Python's round() rounds halves to even)."""
    return math.copysign(math.floor(abs(x) + 0.5), x)


def _fixed(value, decimals):
    decimals = max(decimals, 0)
    scale = 10.0 ** decimals
    r = _round_half_away(value * scale) / scale
    if r == 0.0:
        r = 0.0  # no "-0.00"
    return f"{r:.{decimals}f}"


def _exponent(x):
    return math.floor(math.log10(abs(x)))


def _grouped(number):
    sign = "-" if number.startswith("-") else ""
    body = number[len(sign):]
    integer, dot, frac = body.partition(".")
    if len(integer) < 5:
        return number
    groups = []
    while integer:
        groups.insert(0, integer[-3:])
        integer = integer[:-3]
    return sign + "{,}".join(groups) + dot + frac


def _scientific(value, digits):
    e = _exponent(value)
    mantissa = _fixed(value / 10.0 ** e, digits - 1)
    if mantissa.lstrip("-").startswith("10"):
        e += 1  # 9.996e6 rounds to 10.0e6: renormalise to 1.00e7
        mantissa = _fixed(value / 10.0 ** e, digits - 1)
    return f"\\ensuremath{{{mantissa}\\times10^{{{e}}}}}"


def _needs_scientific(x):
    a = abs(x)
    return a != 0.0 and (a < 1e-4 or a >= 1e6)


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def not_available(reason):
    """What the paper prints where a number cannot be given."""
    return f"n/a ({reason})"


def _missing_or_zero(value):
    """What significant() and given() print without formatting: "n/a" for a missing or non-finite value, "0" for
    zero; None for any other number."""
    if value is None or not is_number(float(value)):
        return "n/a"
    return "0" if float(value) == 0.0 else None


def significant(value, digits=3):
    special = _missing_or_zero(value)
    if special is not None:
        return special
    value = float(value)
    if _needs_scientific(value):
        return _scientific(value, digits)
    e = _exponent(value)
    decimals = digits - 1 - e
    if decimals >= 0:
        s = _fixed(value, decimals)
    else:
        unit = 10.0 ** -decimals
        s = _fixed(_round_half_away(value / unit) * unit, 0)
    if decimals >= 1 and _exponent(float(s)) > e:
        s = _fixed(value, decimals - 1)  # 99.96 -> "100", not "100.0"
    return _grouped(s)


def rounded(value, std_error):
    """(value, error) rounded to the error's second significant digit; ("v", "n/a") without a finite error."""
    if value is None or not math.isfinite(float(value)):
        return "n/a", "n/a"
    value = float(value)
    if std_error is None or not math.isfinite(float(std_error)) or float(std_error) <= 0.0:
        return significant(value, 3), "n/a"
    std_error = float(std_error)
    decimals = 1 - _exponent(std_error)
    if _needs_scientific(std_error):
        error_text = _scientific(std_error, 2)
    elif decimals >= 0:
        error_text = _fixed(std_error, decimals)
    else:
        unit = 10.0 ** -decimals
        error_text = _grouped(_fixed(_round_half_away(std_error / unit) * unit, 0))
    if _needs_scientific(value):
        digits = _exponent(value) + decimals + 1
        if digits >= 1:  # a value written m x 10^e takes its error in the same form
            return _scientific(value, digits), _scientific(std_error, 2)
        return _fixed(value, decimals), error_text  # below the error's last digit: "0.00"
    if decimals >= 0:
        return _fixed(value, decimals), error_text
    unit = 10.0 ** -decimals  # the value rounded to the error's last digit: 2036 +- 1.1e6 -> "0"
    return _grouped(_fixed(_round_half_away(value / unit) * unit, 0)), error_text


def plus_minus(value, std_error):
    """Value and error in one form, set by the larger of the two: both fixed ("0.000262 \\pm 0.000085") or
    both scientific with one exponent ("(3.36 \\pm 0.12)\\times10^{6}")."""
    if value is None or not math.isfinite(float(value)):
        return not_available("no finite estimate")
    v, e = rounded(value, std_error)
    if e == "n/a":
        return f"{v} (s.e.\\ n/a)"
    value, std_error = float(value), float(std_error)
    larger = max(abs(value), std_error)
    if not _needs_scientific(larger):
        if not _needs_scientific(std_error) and not _needs_scientific(value):
            return f"\\ensuremath{{{v} \\pm {e}}}"
        decimals = 1 - _exponent(std_error)  # the error's second significant digit
        return f"\\ensuremath{{{_fixed(value, decimals)} \\pm {_fixed(std_error, decimals)}}}"
    exponent = _exponent(larger)
    decimals = 1 - (_exponent(std_error) - exponent)
    if abs(float(_fixed(larger / 10.0 ** exponent, decimals))) >= 10.0:
        exponent += 1  # 9.996e6 rounds to 10.00e6: one exponent up
        decimals = 1 - (_exponent(std_error) - exponent)
    unit = 10.0 ** exponent
    return (f"\\ensuremath{{({_fixed(value / unit, decimals)} \\pm {_fixed(std_error / unit, decimals)})"
            f"\\times10^{{{exponent}}}}}")


def given(value):
    """A configured value (a scene's or the configuration's, exact as typed) in its shortest form, without the
    padding zeros of significant(): 1e-4 -> "0.0001", 1e7 -> 10^{7}, 2e-5 -> 2\times10^{-5}, 1.69e-5 ->
    1.69\times10^{-5}. significant(x, 3) printed Table 1's E as 1.00\times10^{7} beside the seed paper's 10^{7}
    and the settling threshold as "0.000100 mgd", digits the value does not have. Python only: janssen-fit
    prints no configured value (so no case of tests/fit/number_format_cases.tsv)."""
    special = _missing_or_zero(value)
    if special is not None:
        return special
    value = float(value)
    if _needs_scientific(value):
        e = _exponent(value)
        mantissa = float(f"{value / 10.0 ** e:.12g}")
        if abs(mantissa) >= 10.0:  # 9.9999999999999995e6 / 10^6 reads 10
            e, mantissa = e + 1, mantissa / 10.0
        m = f"{mantissa:.12g}"
        if m in ("1", "-1"):
            return f"\\ensuremath{{{m[:-1]}10^{{{e}}}}}"
        return f"\\ensuremath{{{m}\\times10^{{{e}}}}}"
    return _grouped(f"{value:.12g}")


def integer(n):
    """A count: grouped like the other numbers ("45{,}000", "5000")."""
    return _grouped(str(int(n)))


def identical_repeats(summary):
    """Whether a janssen-fit repeat summary (docs/fit.md) resolves its value with no spread: n >= 2 repeats that all
    gave the same value (sd and s.e. exactly 0), e.g. a fraction of contacts at the Coulomb limit that is 0 in each."""
    s = summary or {}
    return (s.get("status") == "ok" and is_number(s.get("value")) and is_number(s.get("std_error"))
            and float(s["std_error"]) == 0.0)


def same_in_repeats(value, n, digits=3):
    """A value the n repeats all gave (identical_repeats), as src/fit/study.cpp's macros write it: plus_minus printed
    "0 (s.e.\\ n/a)" there, as if an error had been lost."""
    return f"\\ensuremath{{{significant(value, digits)}}}~(the same in all {integer(n)} repeats)"


def check_against(cases_path):
    """Returns the mismatches of this module against the shared case file (empty when all agree)."""
    bad = []
    with open(cases_path) as f:
        for line in f:
            if not line.strip() or line.startswith("#"):
                continue
            fields = line.rstrip("\n").split("\t")
            fn, a, b, expected = fields[0], float(fields[1]), fields[2], fields[3:]
            if fn == "significant":
                got = [significant(a, int(b))]
            elif fn == "rounded":
                got = list(rounded(a, float(b)))
            else:
                got = [plus_minus(a, float(b))]
            if got != expected:
                bad.append(f"{fn}({fields[1]}, {b}): got {got}, expected {expected}")
    return bad


if __name__ == "__main__":
    import sys
    mismatches = check_against(sys.argv[1])
    print("\n".join(mismatches) or "all cases agree")
    sys.exit(1 if mismatches else 0)
