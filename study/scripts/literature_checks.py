"""A reproduction's basic case set beside the published literature, for the reproduction record's README
(record_reproduction.py; docs/reproduction.md, "The published literature").

The expectations are those of docs/physics.md §9 ("Expected results of the study") and §10 (item 6), each with the
tag that section gives it: [S] sourced (the paper's abstract read), [L, p%] a literature result quoted from
memory with the confidence p that the number is right, [I] derived here (Janssen's formula with the
literature's k). They hold at the seed paper's basic case, D = 20 d and mu = 0.3, so the record compares the
case with those values (the paper profile's D20). The dimensional numbers (sigma_sat, lambda) are compared
there only; the smaller profiles have no such case and say so. The numbers without a scale (l/D, k_inf, the
wall mobilisation, phi) are compared at the case nearest to it (mu_w = 0.3, the D closest to 20 d, the
shallower fill), which the table names, so that a scaled-down profile is set beside the literature too.

Each comparison gives one of three verdicts:
  inside        the 95 % interval over repeats (janssen-fit's ci95) overlaps the expected range;
  outside       the interval lies wholly on one side of it;
  not resolved  the number is not resolved (no value, fewer than 2 repeats), or its interval overlaps the
                range but is wider than the range itself (so wide an interval says little about where it lies).
A number without a repeat interval (the bulk packing fraction of a study.json written before it carried its
summary over repeats) is judged on its value alone.
"""
import math

INSIDE, OUTSIDE, UNRESOLVED = "inside", "outside", "not resolved"

BASE_DIAMETER_D = 20.0  # the seed paper's basic container (Table 1), in particle diameters
BASE_FRICTION = 0.3


def _get(tree, *keys):
    for k in keys:
        if not isinstance(tree, dict):
            return None
        tree = tree.get(k)
    return tree


def judge(entry, low, high, scale=1.0):
    """The verdict on one repeat summary {value, ci95, status} (or a bare number) against [low, high], after
    multiplying the value by `scale` (e.g. 1/d for lengths in particle diameters). Returns (verdict, text)."""
    if isinstance(entry, (int, float)) and not isinstance(entry, bool):
        value = entry * scale
        text = f"{value:.3g} (pooled, no repeat interval)"
        return (INSIDE if low <= value <= high else OUTSIDE), text
    if not isinstance(entry, dict) or entry.get("value") is None:
        status = entry.get("status", "absent") if isinstance(entry, dict) else "absent"
        return UNRESOLVED, "not resolved" if status == UNRESOLVED else f"not resolved ({status})"
    value = entry["value"] * scale
    ci = entry.get("ci95")
    if not ci or None in ci:
        return UNRESOLVED, f"{value:.3g}, no 95 % interval ({entry.get('status', 'fewer than 2 repeats')})"
    lo, hi = sorted((ci[0] * scale, ci[1] * scale))
    # Decimals to the half-width's second significant digit ("0.589, 95 % interval 0.589 to 0.589" hid it).
    half = 0.5 * (hi - lo)
    decimals = max(0, 1 - math.floor(math.log10(half))) if half > 0 else 3
    text = (f"{value:.{decimals}f}, 95 % interval {lo:.{decimals}f} to {hi:.{decimals}f} "
            f"({entry.get('n', '?')} repeats)")
    if hi < low or lo > high:
        return OUTSIDE, text
    if hi - lo > high - low:  # it overlaps, but so wide an interval would overlap the range almost anywhere
        return UNRESOLVED, text + "; the interval is wider than the range"
    return INSIDE, text


def expectations():
    """(what, range text, low, high, source, getter(case) -> entry, scale(case), dimensional). A dimensional
    number is compared at D = 20 d only."""
    def per_d(c):
        return 1.0 / c["particle_diameter_m"]

    def per_big_d(c):
        return 1.0 / c["diameter_m"]

    def one(c):
        return 1.0

    return [
        ("saturation stress σ_sat (bottom, Janssen fit)", "0.8–1.4 kPa", 800.0, 1400.0,
         "[I] Janssen with k∞ 0.4–0.7 and φ ≈ 0.6 (docs/physics.md §9)",
         lambda c: _get(c, "summary", "bottom", "janssen", "saturation_stress_Pa"), one, True),
        ("Janssen length λ in d (bottom, Janssen fit)", "24–42", 24.0, 42.0,
         "[I] λ = D/(4 μ_w k) with k∞ 0.4–0.7 (docs/physics.md §9)",
         lambda c: _get(c, "summary", "bottom", "janssen", "lambda_m"), per_d, True),
        ("hydrostatic depth l/D (internal profile, modified fit)", "0.5–1", 0.5, 1.0,
         "[L] Vanel et al. 2000, Landry et al. 2003 (docs/physics.md §9)",
         lambda c: _get(c, "summary", "profile", "modified_hydrostatic", "hydrostatic_depth_m"), per_big_d, False),
        ("stress ratio at depth k∞ (at the wall)", "0.4–0.7", 0.4, 0.7,
         "[I] plateau below 1–2 D, noisy ≥ 0.7 near the top (docs/physics.md §9)",
         lambda c: _get(c, "summary", "stress_ratio", "k_wall", "k_inf"), one, False),
        ("wall friction mobilisation τ_w/(μ_w p_w) (slab mean)", "0.9–1 (walls close to incipient failure)", 0.9, 1.0,
         "[S] Landry, Grest & Plimpton 2004, abstract; 0.9 is this project's reading of 'close to' (docs/physics.md §5.1)",
         lambda c: _get(c, "summary", "wall", "mean_mobilisation"), one, False),
        ("bulk packing fraction φ", "0.60–0.64", 0.60, 0.64,
         "[L, 50 %] Landry et al. 2003, poured and sedimented packings at μ = 0.5 (docs/physics.md §10, item 6)",
         # the repeats' summary (mean and 95 % interval) where study.json has it, else the bare mean
         lambda c: c.get("bulk_packing_fraction_over_repeats") or c.get("bulk_packing_fraction"), one, False),
    ]


def nearest_case(study):
    """(case, exact): the study's case at mu_w = 0.3 whose D is closest to 20 d, the shallower fill where two
    share it (the deep fill has the basic D and friction but 80,000 spheres, not the basic 45,000); exact when
    its D is 20 d. (None, False) without a case at mu_w = 0.3."""
    candidates = []
    for c in study.get("cases", []):
        d, big_d = c.get("particle_diameter_m"), c.get("diameter_m")
        if not d or not big_d or c.get("case", "").startswith("periodic"):
            continue
        if abs((c.get("wall_friction") or 0) - BASE_FRICTION) < 1e-9:
            depth = _get(c, "summary", "stress_ratio", "k_wall", "max_depth_m", "value") or 0
            candidates.append((abs(big_d / d - BASE_DIAMETER_D), depth, c))
    if not candidates:
        return None, False
    distance, _, case = min(candidates, key=lambda t: (t[0], t[1]))
    return case, distance < 1e-6


def verdict_rows(study):
    """The README's table: (what, expected, source, this reproduction, verdict); a dimensional number is 'not
    resolved' with a note when the study has no case at the seed's basic values."""
    case, exact = nearest_case(study)
    rows = []
    for what, expected, low, high, source, getter, scale, dimensional in expectations():
        if case is None or (dimensional and not exact):
            rows.append((what, expected, source, f"no case at D = {BASE_DIAMETER_D:g} d and μ_w = {BASE_FRICTION:g} "
                         "in this profile", UNRESOLVED))
            continue
        verdict, text = judge(getter(case), low, high, scale(case))
        d_over = case["diameter_m"] / case["particle_diameter_m"]
        rows.append((what, expected, source, f"{case['case']} (D = {d_over:g} d): {text}", verdict))
    return rows
