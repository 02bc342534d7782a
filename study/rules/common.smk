# Configuration, its validation, and the table of cases of the chosen profile. No physics here: a case is
# a base scene plus overrides; the numbers come from study/config.yaml.
import json
import math
import os
import shlex
import subprocess

import yaml
from snakemake.utils import validate

validate(config, schema="../config.schema.yaml")

PROFILE = config["profile"]
if PROFILE not in config["profiles"]:
    raise ValueError(
        f"study/config.yaml: profile '{PROFILE}' is not one of {sorted(config['profiles'])} "
        "(choose with --config profile=NAME)")
P = config["profiles"][PROFILE]
D_PARTICLE = config["particle_diameter_m"]
if P["repeats"] > len(config["seeds"]):
    raise ValueError(f"study/config.yaml: profile '{PROFILE}' asks for {P['repeats']} repeats "
                     f"but only {len(config['seeds'])} seeds are listed")
SEEDS = config["seeds"][: P["repeats"]]
BUILD = config.get("build_dir", "build")
DEM = f"{BUILD}/src/app/dem"
FIT = f"{BUILD}/src/fit/janssen-fit"
OUT = f"{config.get('results_dir', 'results')}/{PROFILE}"
SCENES = {"cylinder": "study/scenes/cylinder.yaml", "periodic": "study/scenes/periodic.yaml"}

with open(SCENES["cylinder"]) as f:
    BASE_FRICTION = yaml.safe_load(f)["particles"]["material"]["sliding_friction"]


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
    def cylinder(name, diameter_d, mu, n, batches, kind):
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
    for dd in P["diameters_d"]:
        cylinder(f"D{dd:g}", dd, BASE_FRICTION, particles_in_cylinder(dd, P["fill_height_d"]), P["batches"], "diameter")
    for mu in P["frictions"]:
        if math.isclose(mu, BASE_FRICTION) and base_d in P["diameters_d"]:
            continue  # the base case is already in the diameter series
        cylinder(f"D{base_d:g}_mu{fmt_mu(mu)}", base_d, mu, particles_in_cylinder(base_d, P["fill_height_d"]),
                 P["batches"], "friction")
    deep_n = P.get("deep_particles", particles_in_cylinder(base_d, P["deep_fill_height_d"]))
    cylinder(f"D{base_d:g}_deep", base_d, BASE_FRICTION, deep_n, P["deep_batches"], "deep")
    return cases


CASES = make_cases()


def case_overrides(wildcards):
    case = CASES[wildcards.case]
    sets = [f"--set {shlex.quote(f'{key}={value}')}" for key, value in case["overrides"].items()]
    sets.append(f"--set seed={int(wildcards.seed)}")
    return " ".join(sets)


def case_scene(wildcards):
    return SCENES[CASES[wildcards.case]["scene"]]


def case_runs(wildcards):
    return expand(f"{OUT}/runs/{wildcards.case}/seed{{seed}}.h5", seed=SEEDS)


def case_fits():
    return expand(f"{OUT}/fits/{{case}}.json", case=[c for c in CASES if CASES[c]["scene"] == "cylinder"])


def all_runs():
    return expand(f"{OUT}/runs/{{case}}/seed{{seed}}.h5", case=list(CASES), seed=SEEDS)


def sources(*directories):
    """The files a program is built from: its source directories and the top-level CMakeLists.txt."""
    import glob
    files = ["CMakeLists.txt"]
    for d in directories:
        files += glob.glob(f"{d}/**/*.[ch]pp", recursive=True) + glob.glob(f"{d}/**/*.in", recursive=True)
        files += glob.glob(f"{d}/**/CMakeLists.txt", recursive=True)
    return sorted(files)


def git_version():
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
                particles=c["particles"],
                runs=[f"{OUT}/runs/{name}/seed{s}.h5" for s in SEEDS],
                profiles=[f"{OUT}/profiles/{name}/seed{s}-h{config['slab_heights_d'][0]:g}d.h5" for s in SEEDS],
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


def inputs_of(infos, *keys):
    return [path for info in infos for key in keys for path in (info[key] if isinstance(info[key], list) else [info[key]])]
