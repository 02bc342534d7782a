# Configuration, its validation, and the table of cases of the chosen profile. No physics here: a case is
# a base scene plus overrides; the numbers come from study/config.yaml.
import importlib.util
import json
import math
import os
import re
import shlex
import subprocess

import yaml
from snakemake.utils import validate

# The modules the scripts import (sys.path.insert(0, scriptdir)): inputs of every rule whose script imports
# them, so that an edit of the number formatter or of the settling text reruns what they wrote. Snakemake
# tracks a rule's own script (the code trigger) but not what that script imports.
TEXNUMBERS = "study/scripts/texnumbers.py"
SETTLING_TEXT = "study/scripts/settling_text.py"
SLAB_RULES = "study/scripts/slab_rules.py"
# The words of the configuration check (below), read here while the workflow is parsed and by no rule: the input
# of none, so that an edit of a message reruns nothing (tests/pipeline/dependencies.sh, unread).
CONFIG_PROBLEMS = "study/scripts/config_problems.py"


# The schema and CONFIG_PROBLEMS are found beside this file, as validate() finds the schema (workflow.basedir is the
# main Snakefile's folder, which a workflow that includes the Snakefile from elsewhere moves). The module is loaded
# by its path, not by putting study/scripts on Snakemake's sys.path (where its other scripts' names would be).
_spec = importlib.util.spec_from_file_location(
    "config_problems",
    workflow.current_basedir.join(f"../scripts/{os.path.basename(CONFIG_PROBLEMS)}").get_path_or_uri())
config_problems = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(config_problems)

# Where each value came from (study/config.yaml, a --configfile, a --config KEY=VALUE): every refusal of the
# configuration begins with it (SOURCES.prefix(key path, ...)), as the schema's do; one of a missing key names the
# files read (SOURCES.missing()).
SOURCES = config_problems.workflow_sources(workflow, config)
if "slab_heights_d" in config:
    raise ValueError(
        f"{SOURCES.prefix('slab_heights_d')}slab_heights_d ({config['slab_heights_d']}) is no longer read; expected "
        "slab_height_d, one number in d (the runs measure their profiles at it, and the fits read those; "
        "the trade's slab_height_d knob compares other heights without new runs)")

problems = config_problems.schema_problems(
    config, workflow.current_basedir.join("../config.schema.yaml").get_path_or_uri(), SOURCES)
if problems:
    raise ValueError("\n".join(problems))
validate(config, schema="../config.schema.yaml")  # what it adds is the schema's defaults

PROFILE = config["profile"]
if PROFILE not in config["profiles"]:
    raise ValueError(
        f"{SOURCES.prefix('profile')}profile '{PROFILE}' is not one of {sorted(config['profiles'])} "
        "(choose with --config profile=NAME)")
P = config["profiles"][PROFILE]
D_PARTICLE = config["particle_diameter_m"]
if P["repeats"] > len(config["seeds"]):
    raise ValueError(f"{SOURCES.prefix(f'profiles.{PROFILE}.repeats', 'seeds')}"
                     f"profiles.{PROFILE}.repeats is {P['repeats']}, but only "
                     f"{len(config['seeds'])} seed{' is' if len(config['seeds']) == 1 else 's are'} listed (seeds: {config['seeds']}); expected at most "
                     f"{len(config['seeds'])}, one seed a repeat: lower the repeats or add seeds")
SEEDS = config["seeds"][: P["repeats"]]
BUILD = config.get("build_dir", "build")
DEM = f"{BUILD}/src/app/dem"
FIT = f"{BUILD}/src/fit/janssen-fit"
OUT = f"{config.get('results_dir', 'results')}/{PROFILE}"
SCENES = {"cylinder": "study/scenes/cylinder.yaml", "periodic": "study/scenes/periodic.yaml"}

# d is the pipeline's unit of length (D, the box, the fill and slab heights are given in d) but the spheres are
# the scenes': the two must be one d, or "D = 8 d" is another ratio. Refused rather than passed to the runs as
# particles.diameter: the scenes give their insertion gap and time step in metres and seconds for their own
# spheres, so a d that is not theirs makes no consistent scene either way.
for scene_name, scene_path in SCENES.items():
    with open(scene_path) as f:
        scene_d = float(yaml.safe_load(f)["particles"]["diameter"])
    if not math.isclose(D_PARTICLE, scene_d, rel_tol=1e-12):
        raise ValueError(
            f"{SOURCES.prefix('particle_diameter_m')}"
            f"particle_diameter_m is {D_PARTICLE:g} m, but {scene_path} has particles.diameter: "
            f"{scene_d:g} m; expected the same d (the cases' sizes are multiples of particle_diameter_m, the spheres "
            "are the scene's): change both, and the scenes' lengths given in metres with them")
if P["base_diameter_d"] not in P["diameters_d"]:
    raise ValueError(
        f"{SOURCES.prefix(f'profiles.{PROFILE}.base_diameter_d', f'profiles.{PROFILE}.diameters_d')}"
        f"profiles.{PROFILE}.base_diameter_d is {P['base_diameter_d']:g}, which is not one of "
        f"profiles.{PROFILE}.diameters_d {P['diameters_d']}; expected one of them (the base case is the diameter "
        "series' case at base_diameter_d: the friction series and the deep fill are set beside it)")

with open(SCENES["cylinder"]) as f:
    _cylinder_scene = yaml.safe_load(f)
BASE_FRICTION = _cylinder_scene["particles"]["material"]["sliding_friction"]
# Every cylinder case sets the particles' and the wall's friction to its friction (make_cases): a wall friction of
# the scene's own, apart from the particles', was overridden by the particles' in every case without a word (a user
# who set walls.material.sliding_friction: 0.5 in the scene ran 0.3 everywhere). Refused instead. The scene's wall
# material takes the particles' value when the key is absent (docs/scene.md, walls.material).
_scene_wall_friction = float(((_cylinder_scene.get("walls") or {}).get("material") or {}).get("sliding_friction", BASE_FRICTION))
if not math.isclose(_scene_wall_friction, float(BASE_FRICTION)):
    raise ValueError(
        f"{SCENES['cylinder']}: walls.material.sliding_friction is {_scene_wall_friction:g}, but "
        f"particles.material.sliding_friction is {float(BASE_FRICTION):g}; expected the same: every cylinder case of the "
        "study sets both to its friction (study/config.yaml, profiles.<profile>.frictions, and the particles' for the "
        "diameter series), so the wall's own value would be overridden in every run")
# The friction series is the base case (the scene's friction, at base_diameter_d) and the other frictions listed:
# a list without the scene's friction still ran the base case in the series, while the profile statement gave the
# list ("friction coefficients: 0.4, 0.5") and Table 1 the range the cases had (0.3-0.5).
if not any(math.isclose(mu, BASE_FRICTION) for mu in P["frictions"]):
    raise ValueError(
        f"{SOURCES.prefix(f'profiles.{PROFILE}.frictions')}"
        f"profiles.{PROFILE}.frictions is {P['frictions']}, which does not list the base friction "
        f"{BASE_FRICTION:g} ({SCENES['cylinder']}: particles.material.sliding_friction); expected it among them (the "
        "friction series holds the base case, which has the scene's friction: list it, or change the scene's)")

# The slab height is read only by the final profile measurement, which the fits and the figures read from the run
# files: the runs keep their scene's own measure.slab_height (no override, so that a change of slab_height_d
# simulates nothing again), and where slab_height_d differs from it, rule reslab makes a copy of each run with its
# profile recomputed at slab_height_d (`dem profile RUN --slab-height H`), which is read instead of the run file.
# At the scenes' own height (the paper's 3 d) nothing is copied: the fits read the run files, as they always did.
SLAB_HEIGHT_D = config["slab_height_d"]


def scene_slab_height_m(scene):
    with open(SCENES[scene]) as f:
        s = yaml.safe_load(f)
    return float(s.get("measure", {}).get("slab_height", 3 * float(s["particles"]["diameter"])))  # docs/scene.md


# scene -> whether its runs' own profiles are at another height than slab_height_d (then they are re-profiled).
RESLAB = {scene: not math.isclose(scene_slab_height_m(scene), SLAB_HEIGHT_D * D_PARTICLE, rel_tol=1e-12)
          for scene in SCENES}


def particles_in_cylinder(diameter_d, fill_height_d):
    """Spheres of diameter d filling a cylinder of diameter D to H at packing fraction 0.6."""
    return int(round(1.5 * 0.6 * diameter_d ** 2 * fill_height_d))


def particles_in_box(side_d, fill_height_d):
    """Spheres filling a square box of side L to H at packing fraction 0.6: 0.6 L^2 H / (pi d^3 / 6)."""
    return int(round(0.6 * side_d ** 2 * fill_height_d * 6 / math.pi))


def fmt_mu(mu):
    return f"{mu:g}"


def make_cases():
    cases = {}
    base_d = P["base_diameter_d"]
    made_by = {}  # case name -> the configuration entry that made it

    def cylinder(name, diameter_d, mu, n, batches, kind, entry, key):
        # A case's name prints its D/d and mu with :g (six significant digits): two entries that the schema's
        # uniqueItems tells apart but that print alike (6 and 6.0000001) made one name, and the second case replaced
        # the first in this table without a word (one case fewer, its runs the other's).
        if name in made_by:
            raise ValueError(
                f"{SOURCES.prefix(key, made_by[name][1])}{entry} makes case {name}, as {made_by[name][0]} does; "
                "expected values that differ in the case's name (D/d and mu are printed to six significant digits there)")
        made_by[name] = (entry, key)
        cases[name] = dict(
            scene="cylinder", kind=kind, diameter_d=diameter_d, friction=mu, particles=n, batches=batches,
            overrides={
                "container.diameter": diameter_d * D_PARTICLE,
                "particles.material.sliding_friction": mu,
                "walls.material.sliding_friction": mu,
                "feeding.particles": n,
                "feeding.batches": batches,
                "feeding.settle.max_time": P["settle_max_time_s"],
            })
    side = P["periodic_box_d"]
    n_box = particles_in_box(side, P["fill_height_d"])
    cases["periodic"] = dict(
        scene="periodic", kind="periodic", diameter_d=side, friction=BASE_FRICTION, particles=n_box,
        batches=P["batches"],
        overrides={
            "container.box": f"[{side * D_PARTICLE:g}, {side * D_PARTICLE:g}]",
            "feeding.particles": n_box,
            "feeding.batches": P["batches"],
            "feeding.settle.max_time": P["settle_max_time_s"],
        })
    pre = f"profiles.{PROFILE}."
    for dd in P["diameters_d"]:
        cylinder(f"D{dd:g}", dd, BASE_FRICTION, particles_in_cylinder(dd, P["fill_height_d"]), P["batches"], "diameter",
                 f"{pre}diameters_d entry {dd!r}", f"{pre}diameters_d")
    for mu in P["frictions"]:
        # The base friction itself (the scene's, as YAML reads both) is the base case, already in the diameter series.
        # Only that: a friction within math.isclose's 1e-9 of it (0.3000000001) was taken for it, so that its case
        # ran the scene's 0.3 while the list said otherwise; it prints as the base's (:g) and is refused below with
        # the other near-duplicates.
        if mu == BASE_FRICTION:
            continue
        if fmt_mu(mu) == fmt_mu(BASE_FRICTION):
            raise ValueError(
                f"{SOURCES.prefix(f'{pre}frictions')}"
                f"{pre}frictions entry {mu!r} prints as the base friction {fmt_mu(BASE_FRICTION)} "
                f"({SCENES['cylinder']}: particles.material.sliding_friction) but is not it; expected the base friction "
                "itself or a friction that differs from it in its first six significant digits (its case would be "
                "the base case again under another name)")
        cylinder(f"D{base_d:g}_mu{fmt_mu(mu)}", base_d, mu, particles_in_cylinder(base_d, P["fill_height_d"]),
                 P["batches"], "friction", f"{pre}frictions entry {mu!r}", f"{pre}frictions")
    # The deep fill repeats the base case deeper (its fill is what tells a saturated stress from one still rising):
    # a deep fill no deeper than the base case's was run and called "deep" in the paper.
    base_n = particles_in_cylinder(base_d, P["fill_height_d"])
    deep_n = P.get("deep_particles", particles_in_cylinder(base_d, P["deep_fill_height_d"]))
    if deep_n <= base_n:
        deep_key = f"{pre}deep_particles" if "deep_particles" in P else f"{pre}deep_fill_height_d"
        source = (f"{pre}deep_particles is {deep_n}" if "deep_particles" in P else
                  f"{pre}deep_fill_height_d is {P['deep_fill_height_d']:g}, which makes {deep_n} spheres")
        raise ValueError(
            f"{SOURCES.prefix(deep_key, f'{pre}fill_height_d')}"
            f"{source}, no more than the base case's {base_n} ({pre}fill_height_d: "
            f"{P['fill_height_d']:g}); expected a deeper fill than the base case's (the deep fill repeats the base "
            "case at a greater height)")
    cylinder(f"D{base_d:g}_deep", base_d, BASE_FRICTION, deep_n, P["deep_batches"], "deep", f"{pre}deep_fill_height_d",
             f"{pre}deep_fill_height_d")
    return cases


CASES = make_cases()


def case_overrides(wildcards):
    case = CASES[wildcards.case]
    sets = [f"--set {shlex.quote(f'{key}={value}')}" for key, value in case["overrides"].items()]
    sets.append(f"--set seed={int(wildcards.seed)}")
    return " ".join(sets)


def case_scene(wildcards):
    return SCENES[CASES[wildcards.case]["scene"]]


def profiled_runs(case):
    """The run files of a case whose final profile is at slab_height_d, which the fits and figures read: the runs
    themselves, or where the scene's own slab height is another, their re-profiled copies (rule reslab)."""
    if RESLAB[CASES[case]["scene"]]:
        return [f"{OUT}/reslab/{case}/seed{s}-h{SLAB_HEIGHT_D:g}d.h5" for s in SEEDS]
    return [f"{OUT}/runs/{case}/seed{s}.h5" for s in SEEDS]


def case_runs(wildcards):
    return profiled_runs(wildcards.case)


def case_fits():
    return expand(f"{OUT}/fits/{{case}}.json", case=[c for c in CASES if CASES[c]["scene"] == "cylinder"])


def all_runs():
    return expand(f"{OUT}/runs/{{case}}/seed{{seed}}.h5", case=list(CASES), seed=SEEDS)


def all_profiled_runs():
    """all_runs() with each run's profile at slab_height_d (profiled_runs): the run files at the scenes' own height."""
    return [path for case in CASES for path in profiled_runs(case)]


def sources(*directories):
    """The files a program is built from: its source directories and the top-level CMakeLists.txt."""
    import glob
    files = ["CMakeLists.txt"]
    for d in directories:
        files += glob.glob(f"{d}/**/*.[ch]pp", recursive=True) + glob.glob(f"{d}/**/*.in", recursive=True)
        files += glob.glob(f"{d}/**/CMakeLists.txt", recursive=True)
    return sorted(files)


def git_version():
    """The source tree's version (git describe), printed in the paper (rule study_info's param). --config
    source_version=V is taken instead: tests/pipeline/ci_profile.sh runs the pipeline on a snapshot of the tree and
    gives it the version the tree had when the snapshot was taken (git describe there sees the live tree). Pass it
    quoted, source_version="'V'" (tests/pipeline/snakemake_config.sh, tested by source_version.sh): Snakemake reads
    a --config value as an int or a float first, and a commit hash such as 9702963e0848 is a float (inf)."""
    if config.get("source_version"):
        return config["source_version"]
    try:
        return subprocess.run(["git", "describe", "--always", "--dirty", "--abbrev=12"], capture_output=True,
                              text=True, check=True).stdout.strip()
    except Exception:
        return "unknown"


def case_info(name):
    """What a figure needs to know of a case: its runs, profiles, fit and parameters."""
    c = CASES[name]
    label = (f"periodic {c['diameter_d']:g} d" if c["kind"] == "periodic"
             else f"D = {c['diameter_d']:g} d, μ = {c['friction']:g}" + (", deep" if c["kind"] == "deep" else ""))
    return dict(name=name, label=label, kind=c["kind"], diameter_d=c["diameter_d"], friction=c["friction"],
                particles=c["particles"], base=(name == f"D{P['base_diameter_d']:g}"),
                runs=profiled_runs(name),
                profiles=[f"{OUT}/profiles/{name}/seed{s}-h{SLAB_HEIGHT_D:g}d.h5" for s in SEEDS],
                fit=f"{OUT}/fits/{name}.json")


def diameter_series():
    names = sorted((n for n in CASES if CASES[n]["kind"] == "diameter"), key=lambda n: CASES[n]["diameter_d"])
    return [case_info(n) for n in names]


def friction_series():
    base_d = P["base_diameter_d"]
    names = [n for n in CASES if CASES[n]["kind"] == "friction"
             or (CASES[n]["kind"] == "diameter" and math.isclose(CASES[n]["diameter_d"], base_d))]
    return [case_info(n) for n in sorted(names, key=lambda n: CASES[n]["friction"])]


def deep_case():
    return case_info(f"D{P['base_diameter_d']:g}_deep")


def smallest_case():
    return diameter_series()[0]


def base_case():
    return case_info(f"D{P['base_diameter_d']:g}")


def contrast_case():
    """The container fig8 sets beside the base case: the smallest diameter, or the largest when the base case
    is itself the smallest (a figure never shows one case twice); None when the series has no other case."""
    others = [c for c in diameter_series() if c["name"] != base_case()["name"]]
    if not others:
        return None
    return others[0] if others[0]["diameter_d"] < base_case()["diameter_d"] else others[-1]


def contrast_role():
    c = contrast_case()
    return None if c is None else ("smallest" if c["diameter_d"] < base_case()["diameter_d"] else "largest")


def packing_label(case, role):
    return rf"$D = {case['diameter_d']:g}\,d$, $\mu = {case['friction']:g}$ ({role})"


def inputs_of(infos, *keys):
    return [path for info in infos for key in keys for path in (info[key] if isinstance(info[key], list) else [info[key]])]


# --- The speed-accuracy trade (study/rules/trade.smk): one reference case and one knob at a time. ---
TRADE = f"{OUT}/trade"
if PROFILE not in config["trade"]["profiles"]:
    raise ValueError(
        f"{SOURCES.missing()}trade.profiles has no entry for profile '{PROFILE}'; expected one (keys diameter_d, "
        "fill_height_d, batches, settle_max_time_s, repeats and knobs, as trade.profiles.ci's, the smallest): every "
        "profile's paper has its speed-accuracy trade")
TP = config["trade"]["profiles"][PROFILE]
if TP["repeats"] > len(config["seeds"]):
    raise ValueError(f"{SOURCES.prefix(f'trade.profiles.{PROFILE}.repeats', 'seeds')}"
                     f"trade.profiles.{PROFILE}.repeats is {TP['repeats']}, but only "
                     f"{len(config['seeds'])} seed{' is' if len(config['seeds']) == 1 else 's are'} listed (seeds: {config['seeds']}); expected at most "
                     f"{len(config['seeds'])}, one seed a repeat: lower the repeats or add seeds")
TRADE_SEEDS = config["seeds"][: TP["repeats"]]
with open(SCENES["cylinder"]) as f:
    TRADE_SCENE = yaml.safe_load(f)


def trade_reference():
    """The reference's physics, from the base scene (PyYAML reads 1.0e7 as a string: float() throughout)."""
    s = TRADE_SCENE
    mat = s["particles"]["material"]
    radius = 0.5 * float(s["particles"]["diameter"]) * (1 - float(s["particles"].get("diameter_spread", 0)))
    ref = dict(youngs_modulus=float(mat["youngs_modulus"]), poisson_ratio=float(mat["poisson_ratio"]),
               density=float(s["particles"]["density"]), radius=radius, dt=float(s["time"]["step"]),
               dissipation_time=float(s["contact"]["normal"]["dissipation_time"]),
               damping_prefactor=float(s["contact"]["normal"]["damping_prefactor"]),
               settle_kinetic_energy=float(s["feeding"]["settle"]["kinetic_energy"]),
               rolling_friction=float(mat["rolling_friction"]))
    return ref


TRADE_REF = trade_reference()


def trade_geometry(fill_height_d):
    n = particles_in_cylinder(TP["diameter_d"], fill_height_d)
    return {"container.diameter": TP["diameter_d"] * D_PARTICLE, "feeding.particles": n,
            "feeding.batches": TP["batches"], "feeding.settle.max_time": TP["settle_max_time_s"]}


def trade_knob_overrides(knob, v):
    """The scene overrides (beyond the reference's) that set one knob to v; None for the knobs that need no run."""
    ref = TRADE_REF
    # A time step in Rayleigh times is written "X*rayleigh" ("reference*rayleigh": the base scene's dt/T_R);
    # study/scripts/trade_run.py resolves it with the engine's own T_R (`dem check --json`, docs/physics.md §3),
    # so the pipeline never computes the Rayleigh time itself.
    if knob == "dt_over_rayleigh":
        return {"time.step": f"{v:g}*rayleigh", "time.allow_unstable": "true"}
    if knob == "youngs_modulus_Pa":
        # beta = p A (k_H / m*)^(2/5) fixes the restitution (docs/physics.md 2.3); k_H ~ E, so A ~ E^(-2/5).
        a = ref["dissipation_time"] * (v / ref["youngs_modulus"]) ** -0.4
        return {"particles.material.youngs_modulus": f"{v:g}", "walls.material.youngs_modulus": f"{v:g}",
                "time.step": "reference*rayleigh", "contact.normal.dissipation_time": f"{a:.6g}"}
    if knob == "settle_kinetic_energy":
        return {"feeding.settle.kinetic_energy": f"{v:g}"}
    if knob == "settle_max_time_s":
        return {"feeding.settle.max_time": f"{v:g}"}
    if knob == "fill_height_d":
        return {"feeding.particles": particles_in_cylinder(TP["diameter_d"], v)}
    if knob == "rolling_friction_m":
        return {"particles.material.rolling_friction": f"{v:g}", "walls.material.rolling_friction": f"{v:g}"}
    if knob == "damping_prefactor":
        return {"contact.normal.damping_prefactor": f"{v:g}"}
    return None


TRADE_PREFIX = {"dt_over_rayleigh": "dt", "youngs_modulus_Pa": "E", "settle_kinetic_energy": "ke",
                "settle_max_time_s": "maxt", "fill_height_d": "fill", "rolling_friction_m": "mur",
                "damping_prefactor": "damp", "slab_height_d": "slab", "assignment": "assign-", "repeats": "rep"}


def trade_reference_value(knob):
    ref = TRADE_REF
    # dt/T_R of the reference is the engine's (`dem check --json`): trade_table.py reads it there.
    return {"dt_over_rayleigh": None, "youngs_modulus_Pa": ref["youngs_modulus"],
            "settle_kinetic_energy": ref["settle_kinetic_energy"], "settle_max_time_s": TP["settle_max_time_s"],
            "fill_height_d": TP["fill_height_d"], "rolling_friction_m": ref["rolling_friction"],
            "damping_prefactor": ref["damping_prefactor"], "slab_height_d": SLAB_HEIGHT_D,
            "assignment": "branch", "repeats": TP["repeats"]}[knob]


def trade_value_name(knob, v):
    """The value's part of a trade case name: 0.4, 1e6, 6e-6, 2d (slab heights), centre."""
    if isinstance(v, str):
        return v
    text = f"{v:g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return f"{text}d" if knob == "slab_height_d" else text


def make_trade_cases():
    """name -> knob, value, kind (run: own simulations; reslab: copies of the reference runs re-profiled;
    refit: the reference runs fitted otherwise), the run overrides and the fit's options."""
    base = trade_geometry(TP["fill_height_d"])
    cases = {"ref": dict(knob="reference", value="", kind="run", overrides=base, seeds=TRADE_SEEDS)}
    made_by = {}  # trade case name -> the knob entry that made it
    for knob, values in TP["knobs"].items():
        for v in values:
            # A knob set to the reference's own value is the reference again (the same runs, or copies of them):
            # it was judged "safe" with no saving, a setting counted that moves nothing. slab_height_d changed to
            # a value that the trade's slab_height_d knob lists made one (the ci profile's knobs list 2 d).
            ref_v = trade_reference_value(knob)
            if ref_v is not None and knob != "repeats" and (
                    v == ref_v if isinstance(v, str) or isinstance(ref_v, str) else math.isclose(v, ref_v, rel_tol=1e-9)):
                source = {"slab_height_d": "slab_height_d", "settle_max_time_s": f"trade.profiles.{PROFILE}.settle_max_time_s",
                          "fill_height_d": f"trade.profiles.{PROFILE}.fill_height_d",
                          "assignment": "the fitter's default"}.get(knob, SCENES["cylinder"])
                show = lambda x: x if isinstance(x, str) else f"{x:g}"  # noqa: E731
                # the reference's value is a key of the configuration for these three (the others are a scene's)
                keys = [f"trade.profiles.{PROFILE}.knobs.{knob}"] + ([source] if knob in (
                    "slab_height_d", "settle_max_time_s", "fill_height_d") else [])
                raise ValueError(
                    f"{SOURCES.prefix(*keys)}trade.profiles.{PROFILE}.knobs.{knob} entry {show(v)} is the reference's own "
                    f"value ({source}: {show(ref_v)}); expected values other than the reference's (a knob moves one setting away "
                    "from the reference: remove the entry, or the knob)")
            name = f"{TRADE_PREFIX[knob]}{trade_value_name(knob, v)}"
            # The name prints the value with :g (six significant digits), as a study case's does: two entries that
            # the schema's uniqueItems tells apart (0.4 and 0.40000001) made one name, and the second case replaced
            # the first without a word (one row fewer in the trade's table, its runs the other's settings).
            entry = f"trade.profiles.{PROFILE}.knobs.{knob} entry {v if isinstance(v, str) else f'{v!r}'}"
            if name in made_by:
                raise ValueError(
                    f"{SOURCES.prefix(f'trade.profiles.{PROFILE}.knobs.{knob}')}"
                    f"{entry} makes trade case {name}, as {made_by[name]} does; expected values that "
                    "differ in the case's name (a knob's value is printed to six significant digits there)")
            made_by[name] = entry
            case = dict(knob=knob, value=v, kind="run", seeds=TRADE_SEEDS, overrides=None)
            extra = trade_knob_overrides(knob, v)
            if extra is not None:
                case["overrides"] = {**base, **extra}
            elif knob == "slab_height_d":
                case["kind"] = "reslab"
            else:
                case["kind"] = "refit"
                if knob == "repeats":
                    if v >= TP["repeats"]:
                        raise ValueError(
                            f"{SOURCES.prefix(f'trade.profiles.{PROFILE}.knobs.repeats', f'trade.profiles.{PROFILE}.repeats')}"
                            f"{entry} is not below trade.profiles.{PROFILE}.repeats: {TP['repeats']}; "
                            "expected fewer repeats than the reference's (the knob fits the first r of the reference's "
                            "repeats: lower the entry, or raise the reference's repeats)")
                    case["seeds"] = TRADE_SEEDS[:v]
            cases[name] = case
    return cases


TRADE_CASES = make_trade_cases()
TRADE_RUN_CASES = [n for n, c in TRADE_CASES.items() if c["kind"] == "run"]


def trade_overrides(wildcards):
    case = TRADE_CASES[wildcards.tcase]
    return [f"{k}={v}" for k, v in case["overrides"].items()] + [f"seed={int(wildcards.seed)}"]


def trade_statuses(wildcards):
    """The simulations whose cost a trade case carries: its own, or the reference's it reuses."""
    case = TRADE_CASES[wildcards.tcase]
    source = wildcards.tcase if case["kind"] == "run" else "ref"
    return [f"{TRADE}/runs/{source}/seed{s}.json" for s in case["seeds"]]


def trade_fit_runs(wildcards):
    case = TRADE_CASES[wildcards.tcase]
    if case["kind"] == "reslab":
        return [f"{TRADE}/reslab/{wildcards.tcase}/seed{s}.h5" for s in case["seeds"]]
    source = wildcards.tcase if case["kind"] == "run" else "ref"
    return [f"{TRADE}/runs/{source}/seed{s}.h5" for s in case["seeds"]]


def trade_reslab_runs(wildcards):
    """The re-profiled copies a slab-height case fits (made by rule trade_reslab); none for the others."""
    return trade_fit_runs(wildcards) if TRADE_CASES[wildcards.tcase]["kind"] == "reslab" else []


def trade_reprofile_height(wildcards):
    """The slab height (m) at which trade_fit.py re-profiles copies of a case's runs before fitting them: the study's,
    where it is not the scene's own (RESLAB), for every case but the slab-height knob's (whose copies rule
    trade_reslab made at the knob's height); None otherwise. Done in the fit job, not by a rule of copies as for
    the study's runs: a trade run that blew up leaves no run file to copy, only its status."""
    if not RESLAB["cylinder"] or TRADE_CASES[wildcards.tcase]["kind"] == "reslab":
        return None
    return SLAB_HEIGHT_D * D_PARTICLE


def trade_fit_options(wildcards):
    case = TRADE_CASES[wildcards.tcase]
    return ["--assignment", case["value"]] if case["knob"] == "assignment" else []


def trade_all_statuses():
    return [f"{TRADE}/runs/{n}/seed{s}.json" for n in TRADE_RUN_CASES for s in TRADE_CASES[n]["seeds"]]


def trade_fits():
    return [f"{TRADE}/fits/{n}.json" for n in TRADE_CASES]


def trade_cases_info():
    """What the table and figure need of each trade case (plain values, so that a change reruns them); particles:
    the spheres of the runs whose cost the case carries (its own, or the reference's), the factor that turns
    their steps into particle-steps, the trade's deterministic cost."""
    source = lambda c: c if c["kind"] == "run" else TRADE_CASES["ref"]
    return {n: dict(knob=c["knob"], value=c["value"], kind=c["kind"], repeats=len(c["seeds"]),
                    particles=int(source(c)["overrides"]["feeding.particles"]),
                    reference=(trade_reference_value(c["knob"]) if c["knob"] != "reference" else ""))
            for n, c in TRADE_CASES.items()}


# --- Every scene a run of this profile gets, checked before any job starts. ---
def key_text(path, value, entry=False):
    """A key of the configuration as a refusal names it, with its value, and its key path (for SOURCES.prefix)."""
    return path, (f"{path} entry {value:g}" if entry else f"{path}: {value:g}")


def study_case_keys(name):
    """Where each override of a study case comes from in the configuration: scene key -> config keys."""
    c, pre = CASES[name], f"profiles.{PROFILE}."
    own = lambda key: key_text(f"{pre}{key}", P[key])
    size = (key_text(f"{pre}periodic_box_d", P["periodic_box_d"]) if c["kind"] == "periodic"
            else key_text(f"{pre}diameters_d", c["diameter_d"], entry=True) if c["kind"] == "diameter"
            else key_text(f"{pre}base_diameter_d", c["diameter_d"]))
    fill = (own("deep_particles") if c["kind"] == "deep" and "deep_particles" in P
            else own("deep_fill_height_d") if c["kind"] == "deep" else own("fill_height_d"))
    friction = [key_text(f"{pre}frictions", c["friction"], entry=True)] if c["kind"] == "friction" else []
    return {"container.diameter": [size], "container.box": [size], "feeding.particles": [fill, size],
            "feeding.batches": [own("deep_batches" if c["kind"] == "deep" else "batches")],
            "feeding.settle.max_time": [own("settle_max_time_s")],
            "particles.material.sliding_friction": friction, "walls.material.sliding_friction": friction}


def trade_case_keys(name):
    c, pre = TRADE_CASES[name], f"trade.profiles.{PROFILE}."
    own = lambda key: key_text(f"{pre}{key}", TP[key])
    keys = {"container.diameter": [own("diameter_d")], "feeding.particles": [own("fill_height_d"), own("diameter_d")],
            "feeding.batches": [own("batches")], "feeding.settle.max_time": [own("settle_max_time_s")]}
    for key in trade_knob_overrides(c["knob"], c["value"]) or {}:
        keys[key] = [key_text(f"{pre}knobs.{c['knob']}", c["value"], entry=True)]
    return keys


def dem_is_current():
    """dem is built and no newer than its sources (else build_dem runs first, and an older dem may not know a
    scene key the new one reads)."""
    if not os.access(DEM, os.X_OK):
        return False
    return os.path.getmtime(DEM) >= max(os.path.getmtime(f) for f in sources("src/dem", "src/h5", "src/app"))


def check_case_scenes():
    """Each case's scene (study and trade), so that a value the engine refuses is named by the key of this file
    that made it, before any simulation starts, not by the run that fails mid-pipeline. First the one rule the
    pipeline itself makes (a sphere a batch at least), then `dem check` on each resolved scene (about 20 ms a
    scene: 0.5 s for the quick profile's 21) where dem is built and current; until then (a fresh clone run
    straight through Snakemake; make builds the programs first) dem run checks each scene when it starts."""
    scenes = [(f"case {n}", SCENES[c["scene"]], c["overrides"], study_case_keys(n)) for n, c in CASES.items()]
    scenes += [(f"trade case {n}", SCENES["cylinder"], TRADE_CASES[n]["overrides"], trade_case_keys(n))
               for n in TRADE_RUN_CASES]

    def named(keys, scene_keys):
        """The keys of the configuration that set these scene keys, after where their values came from."""
        named_keys = dict.fromkeys(k for s in scene_keys for k in keys.get(s, []))
        return (SOURCES.prefix(*dict.fromkeys(path for path, _ in named_keys))
                + ", ".join(text for _, text in named_keys))

    for what, scene, overrides, keys in scenes:
        n, batches = int(overrides["feeding.particles"]), int(overrides["feeding.batches"])
        if n < batches:
            raise ValueError(
                f"{named(keys, ['feeding.particles', 'feeding.batches'])} (the settings of "
                f"{what}) make {n} spheres in {batches} batches; expected at least one sphere a batch (N = 0.9 (D/d)^2 x fill height "
                "for a cylinder: raise the fill height or lower the batches)")
    if not dem_is_current():
        return
    for what, scene, overrides, keys in scenes:
        # A time step in Rayleigh times is resolved by trade_run.py with the engine's own T_R and checked there.
        sets = [f"{k}={v}" for k, v in overrides.items() if not str(v).endswith("*rayleigh")]
        if len(sets) < len(overrides):
            sets.append("time.allow_unstable=true")
        check = subprocess.run([DEM, "check", scene, "--quiet"] + [a for kv in sets for a in ("--set", kv)],
                               capture_output=True, text=True)
        if check.returncode != 0:
            message = check.stderr.strip().removeprefix("dem: error: ")
            mentioned = [s for s in overrides if s in message]
            # A key of the base scene that no case overrides (time.step too large for the material) is the scene's
            # own: it was blamed on every key of this file that made the case ("profiles.ci.diameters_d entry 6,
            # profiles.ci.fill_height_d: 20, ... make a scene that `dem check` refuses: ... 'time.step' ...").
            refused = re.search(r"scene key '([^']+)'", message)
            if not mentioned and refused and refused.group(1) not in overrides:
                raise ValueError(f"{message} (the base scene of {what} and of every case made from it; no key of "
                                 f"study/config.yaml sets {refused.group(1)}: change it in {scene})")
            mentioned = mentioned or list(overrides)
            raise ValueError(f"{named(keys, mentioned)} (the settings of {what}) make a scene "
                             f"that `dem check` refuses: {message}")


check_case_scenes()


# janssen-fit fits each run's stress profile over its slabs, at least --min-points of them (5, its default; docs/fit.md)
# and only those whose centre lies deeper than --min-profile-depth (2 d, its default) below the free surface: a slab
# height that leaves a fill fewer slabs was run to the end and then refused by the fitter (its profile "has 1 usable
# points, at least 5 needed", after every simulation of the ci profile at slab_height_d: 25). Refused here instead,
# before any job. The count is the fitter's, on the fill height the cases are made for (fill_height_d: N fills the
# cylinder to it at packing fraction 0.6): the slabs stand on the floor, slab i (from 0) has its centre at
# (i + 1/2) h, and it is kept where H - (i + 1/2) h > 2 d. Counting slab heights (H / h >= 5) let a fill of 15.5 d in
# slabs of 3 d through (5.17 slab heights, 4 slabs kept). A packing denser than 0.6 has its surface a little lower
# than H and may keep one slab fewer than this expects: janssen-fit counts the slabs again on the surface the run
# measured and reports such a repeat's profile fits "not resolved", naming the slabs kept and needed (docs/fit.md,
# "Too few slabs"). The two numbers are the fitter's defaults, read from its header (one definition).
def fitter_default(name):
    """A default of janssen-fit, `inline constexpr <type> NAME = VALUE;` in src/fit/case_analysis.hpp."""
    header = "src/fit/case_analysis.hpp"
    with open(header, encoding="utf-8") as f:
        found = re.search(rf"inline constexpr [\w:]+ {name} = ([0-9.]+);", f.read())
    if not found:
        raise ValueError(f"{header}: no 'inline constexpr ... {name} = <number>;' (the study's slab count reads it)")
    return float(found.group(1))


MIN_PROFILE_SLABS = int(fitter_default("default_min_points"))
FIT_MIN_PROFILE_DEPTH_D = fitter_default("default_min_profile_depth_d")


def fitted_slab_count(fill_d, slab_d):
    """The slabs of height slab_d (in d) from the floor whose centres lie deeper than FIT_MIN_PROFILE_DEPTH_D below a
    surface at fill_d: the points of janssen-fit's profile fit."""
    n = 0
    while fill_d - (n + 0.5) * slab_d > FIT_MIN_PROFILE_DEPTH_D:
        n += 1
    return n


def check_slab_counts():
    pre, tpre = f"profiles.{PROFILE}.", f"trade.profiles.{PROFILE}."
    # (fill, slab, the fill's key path and text, the slab's key path and text, whose settings they are)
    columns = [(P["fill_height_d"], SLAB_HEIGHT_D, key_text(f"{pre}fill_height_d", P["fill_height_d"]),
                key_text("slab_height_d", SLAB_HEIGHT_D), "the study's cylinder cases"),
               (TP["fill_height_d"], SLAB_HEIGHT_D, key_text(f"{tpre}fill_height_d", TP["fill_height_d"]),
                key_text("slab_height_d", SLAB_HEIGHT_D), "the trade's reference")]
    columns += [(v, SLAB_HEIGHT_D, key_text(f"{tpre}knobs.fill_height_d", v, entry=True),
                 key_text("slab_height_d", SLAB_HEIGHT_D), f"trade case {n}")
                for n, c in TRADE_CASES.items() if c["knob"] == "fill_height_d" for v in [c["value"]]]
    columns += [(TP["fill_height_d"], v, key_text(f"{tpre}fill_height_d", TP["fill_height_d"]),
                 key_text(f"{tpre}knobs.slab_height_d", v, entry=True), f"trade case {n}")
                for n, c in TRADE_CASES.items() if c["knob"] == "slab_height_d" for v in [c["value"]]]
    for fill, slab, (fill_path, fill_key), (slab_path, slab_text), what in columns:
        kept = fitted_slab_count(fill, slab)
        if kept < MIN_PROFILE_SLABS:
            raise ValueError(
                f"{SOURCES.prefix(slab_path, fill_path)}{slab_text} and {fill_key} (the settings of {what}) make a fill "
                f"{fill / slab:.3g} slab heights high, of which {kept} slab{' lies' if kept == 1 else 's lie'} deeper than "
                f"{FIT_MIN_PROFILE_DEPTH_D:g} d below the surface; expected at least {MIN_PROFILE_SLABS} (janssen-fit "
                f"fits the stress profile over at least {MIN_PROFILE_SLABS} slabs, its --min-points, whose centres lie "
                f"deeper than its --min-profile-depth, {FIT_MIN_PROFILE_DEPTH_D:g} d): lower the slab height or raise "
                "the fill")


check_slab_counts()


# The thinnest slab dem profile accepts, src/dem/scene/scene.hpp (one definition). The study's height reaches no run
# (only dem profile in the reslab jobs, after every simulation), so it is checked here, before any job starts.
def min_slab_height_d():
    header = "src/dem/scene/scene.hpp"
    with open(header, encoding="utf-8") as f:
        found = re.search(r"inline constexpr double kMinSlabHeightOverDiameter = ([0-9.eE+-]+);", f.read())
    if not found:
        raise ValueError(f"{header}: no 'inline constexpr double kMinSlabHeightOverDiameter = <number>;' (the study's "
                         "slab height check reads it)")
    return float(found.group(1))


def check_thin_slabs():
    thinnest = min_slab_height_d()
    heights = [("slab_height_d", SLAB_HEIGHT_D, False)]
    heights += [(f"trade.profiles.{PROFILE}.knobs.slab_height_d", c["value"], True)
                for c in TRADE_CASES.values() if c["knob"] == "slab_height_d"]
    for key, h, entry in heights:
        if h < thinnest:
            path, text = key_text(key, h, entry)
            raise ValueError(
                f"{SOURCES.prefix(path)}{text} is below {thinnest:g}; expected a slab height of at least {thinnest:g} d "
                "(the thinnest slab dem profile accepts, docs/scene.md measure.slab_height)")


check_thin_slabs()
