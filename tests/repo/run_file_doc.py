#!/usr/bin/python3
"""docs/run-file.md against what `dem` writes, both ways.

Runs a small feeding scene in a cylinder, a small one in a periodic box, a plain run with snapshots and
`dem profile --out`, then reads the page's tables (and the prose of /particles and /samples) and checks, for
each group the page describes:
  * every item it documents is in the files, as a dataset or an attribute as documented, with the documented
    `unit` attribute and shape (n_batches, n_slabs, n contacts or particles, the fixed 32 and 33);
  * every item in the files is documented (an undocumented dataset or attribute is a drift too).
Conditional items are taken at their word: "(cylinder only)", "(periodic only)", "interior bands only",
`failure` only in failed runs. Fails, naming each mismatch, when the page and the program disagree.

Usage: run_file_doc.py DEM_EXE SOURCE_DIR WORK_DIR [RUN_FILE_MD]
"""
import os
import re
import subprocess
import sys

import h5py

dem, source, work = sys.argv[1:4]
doc_path = sys.argv[4] if len(sys.argv) > 4 else os.path.join(source, "docs", "run-file.md")
os.makedirs(work, exist_ok=True)
errors = []
checked = 0


def run(*args):
    r = subprocess.run([dem, *args], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"FAIL: dem {' '.join(args)} exited {r.returncode}: {r.stderr}")


silo = os.path.join(source, "scenes", "demo-silo.yaml")
small = ["--set", "feeding.particles=120", "--set", "feeding.batches=2", "--set", "feeding.settle.min_time=0.01",
         "--set", "feeding.settle.max_time=0.03", "--quiet", "--threads", "1"]
cyl = os.path.join(work, "cylinder.h5")
box = os.path.join(work, "periodic.h5")
plain = os.path.join(work, "plain.h5")
prof = os.path.join(work, "profile.h5")
for f in (cyl, box, plain, prof):
    if os.path.exists(f):
        os.remove(f)
run("run", silo, "--out", cyl, "--set", "container.diameter=0.012", *small)
run("run", silo, "--out", box, "--set", "container.side=periodic", "--set", "container.diameter=null",
    "--set", "container.box=[0.012,0.012]", *small)
run("run", os.path.join(source, "tests", "scenes", "v7_slide_to_roll.yaml"), "--out", plain, "--quiet",
    "--set", "time.duration=0.001", "--set", "output.sample_interval=5e-4")
run("profile", cyl, "--out", prof, "--quiet")

# ------------------------------------------------------------------ the page, section by section
doc = open(doc_path, encoding="utf-8").read()
sections = {}
for m in re.finditer(r"^## ([^\n]*)\n(.*?)(?=^## |\Z)", doc, re.S | re.M):
    sections[m.group(1)] = m.group(2)


def section(start):
    found = [body for title, body in sections.items() if title.startswith(start)]
    if len(found) != 1:
        sys.exit(f"FAIL: {doc_path}: no single section '## {start}...' (is the page's layout still the same?)")
    return found[0]


def names(cell):
    """The item names of a table cell: `a`, `b`; `x_0` … `x_3` is the range."""
    out = []
    for a, b in re.findall(r"`([A-Za-z_0-9]+)`(?:\s*…\s*`([A-Za-z_0-9]+)`)?", cell):
        if b:
            stem, lo, hi = re.match(r"(.*?)(\d+)$", a).group(1), int(re.search(r"\d+$", a).group()), int(
                re.search(r"\d+$", b).group())
            out += [f"{stem}{k}" for k in range(lo, hi + 1)]
        else:
            out.append(a)
    return out


def tables(body):
    """Each markdown table of a section: (header cells, rows of cells)."""
    result = []
    for block in re.findall(r"((?:^\|.*\n)+)", body, re.M):
        lines = [l for l in block.splitlines() if not re.match(r"^\|[-| :]+\|$", l)]
        split = [[c.strip() for c in re.split(r"(?<!\\)\|", l)[1:-1]] for l in lines]
        result.append((split[0], split[1:]))
    return result


def text(v):
    return v.decode() if isinstance(v, bytes) else v


def check_group(where, group, datasets, attributes, conditional=()):
    """datasets: {name: (unit or None, shape or None)}; attributes: set. Both ways."""
    global checked
    have_d = {k for k, v in group.items() if isinstance(v, h5py.Dataset)}
    have_g = {k for k, v in group.items() if isinstance(v, h5py.Group)}
    have_a = set(group.attrs)
    for name, (unit, shape) in datasets.items():
        checked += 1
        if name not in have_d:
            errors.append(f"{where}: documented dataset '{name}' is not in the file")
            continue
        ds = group[name]
        if unit is not None and text(ds.attrs.get("unit")) != unit:
            errors.append(f"{where}/{name}: unit attribute {text(ds.attrs.get('unit'))!r}, documented {unit!r}")
        if shape is not None and tuple(ds.shape) != shape:
            errors.append(f"{where}/{name}: shape {ds.shape}, documented {shape}")
    for name in attributes:
        checked += 1
        if name not in have_a:
            errors.append(f"{where}: documented attribute '{name}' is not in the file")
    for name in sorted(have_d - set(datasets)):
        errors.append(f"{where}: dataset '{name}' is in the file but not in {os.path.basename(doc_path)}")
    for name in sorted(have_a - set(attributes) - set(conditional)):
        errors.append(f"{where}: attribute '{name}' is in the file but not in {os.path.basename(doc_path)}")
    return have_g


def shape_of(cell, n):
    """A documented shape: "n", "n × 3", "32", "dataset, 33" (n: the group's length)."""
    cell = cell.replace("dataset,", "").strip()
    dims = [d.strip() for d in cell.split("×")]
    try:
        return tuple(n if d == "n" else int(d) for d in dims)
    except ValueError:
        return None


files = {p: h5py.File(p, "r") for p in (cyl, box, plain, prof)}
C, B, P, F = files[cyl], files[box], files[plain], files[prof]

# Root attributes of a run (failure: failed runs only).
root_attrs = set()
for header, rows in tables(section("Root attributes")):
    for row in rows:
        root_attrs |= set(names(row[0]))
for f in (C, B, P):
    check_group(f"{os.path.basename(f.filename)}:/", f, {}, root_attrs - {"failure"}, conditional={"failure"})

# /container: the side's own attributes.
cont = {}
for header, rows in tables(section("`/container`")):
    for row in rows:
        for n in names(row[0]):
            cont[n] = row[2]
for f, side in ((C, "cylinder"), (B, "periodic"), (P, "none")):
    want = {n for n, meaning in cont.items()
            if not ("cylinder only" in meaning and side != "cylinder") and not ("periodic only" in meaning and side != "periodic")}
    check_group(f"{os.path.basename(f.filename)}:/container", f["container"], {}, want)
    if text(f["container"].attrs["side"]) != side:
        errors.append(f"{f.filename}: /container side {f['container'].attrs['side']!r}, expected {side!r}")

# /material.
mat = set()
for header, rows in tables(section("`/material`")):
    for row in rows:
        mat |= set(names(row[0]))
for f in (C, B, P):
    check_group(f"{os.path.basename(f.filename)}:/material", f["material"], {}, mat)

# /batches.
n_batches = len(C["batches/index"])
if n_batches != 2:
    errors.append(f"/batches has {n_batches} rows, the scene fed 2 batches")
bat = {}
for header, rows in tables(section("`/batches`")):
    for row in rows:
        for n in names(row[0]):
            bat[n] = (row[1], (n_batches,))
for f in (C, B):
    check_group(f"{os.path.basename(f.filename)}:/batches", f["batches"], bat, set())

# /profile/<assignment>.
prof_attrs, prof_sets = set(), {}
for header, rows in tables(section("`/profile/<assignment>`")):
    for row in rows:
        if header[0] == "attribute":
            prof_attrs |= set(names(row[0]))
        elif header[0] == "dataset":
            for n in names(row[0]):
                prof_sets[n] = row[1]
for f in (C, B, F):
    for a in ("centre", "branch"):
        g = f[f"profile/{a}"]
        slabs = len(g["z_bottom_m"])
        check_group(f"{os.path.basename(f.filename)}:/profile/{a}", g,
                    {n: (u, (slabs,)) for n, u in prof_sets.items()}, prof_attrs)
    if set(f["profile"]) != {"centre", "branch"}:
        errors.append(f"{f.filename}: /profile holds {sorted(f['profile'])}, documented centre and branch")

# /statistics: the top table (its datasets and groups), then each group's items.
stat_top, stat_item = tables(section("`/statistics`"))[:2]
top_sets, top_groups = {}, []
for row in stat_top[1]:
    kind = row[1]
    if kind.startswith("dataset"):
        for n in names(row[0]):
            top_sets[n] = (row[2], shape_of(kind, None))
    elif kind.startswith("group"):
        top_groups += names(row[0])
item_sets, item_attrs, band_only = {}, set(), set()
for row in stat_item[1]:
    what = row[0]
    if "attribute" in what:
        item_attrs |= set(names(what))
        if "interior bands only" in what:
            band_only |= set(names(what))
    else:
        for n in names(what):
            item_sets[n] = (row[2], shape_of(row[1], None))
for f in (C, B, F):
    s = f["statistics"]
    groups = check_group(f"{os.path.basename(f.filename)}:/statistics", s, top_sets, set())
    if groups != set(top_groups):
        errors.append(f"{f.filename}: /statistics groups {sorted(groups)}, documented {sorted(top_groups)}")
    for gname in groups & set(top_groups):
        want = item_attrs if gname.startswith("interior_band") else item_attrs - band_only
        check_group(f"{os.path.basename(f.filename)}:/statistics/{gname}", s[gname], item_sets, want)

# /contacts.
for f in (C, B, P):
    n = len(f["contacts/i"])
    want = {}
    for header, rows in tables(section("`/contacts`")):
        for row in rows:
            for name in names(row[0]):
                want[name] = (row[2], shape_of(row[1], n))
    check_group(f"{os.path.basename(f.filename)}:/contacts", f["contacts"], want, set())

# /particles and /samples: their prose names the datasets with their shapes in brackets ("(n × 3)", "(n)").
def prose_datasets(body, n):
    out = {}
    pending = []
    for m in re.finditer(r"`([A-Za-z_]+)`|\((n(?: × \d+)?)[,)]", body.split("\n\n")[0]):
        if m.group(1):
            pending.append(m.group(1))
        else:
            for p in pending:
                out[p] = (None, shape_of(m.group(2), n))
            pending = []
    return out


unit_of_suffix = {"_m": "m", "_m_s": "m/s", "_rad_s": "rad/s", "_kg": "kg", "_Pa": "Pa"}


def with_units(ds):
    out = {}
    for name, (_, shape) in ds.items():
        unit = next((u for s, u in sorted(unit_of_suffix.items(), key=lambda kv: -len(kv[0])) if name.endswith(s)), None)
        out[name] = (unit, shape)
    return out


part_body = section("`/particles`").strip()
for f in (C, B, P):
    n = len(f["particles/radius_m"])
    ds = prose_datasets(part_body, n)
    check_group(f"{os.path.basename(f.filename)}:/particles", f["particles"], with_units(ds), set())

samp_body = section("`/samples/").strip()
paragraph = samp_body.split("\n\n")[0]
sample_sets = re.search(r"datasets\s+(.*?)as\s+in\s+`/particles`", paragraph, re.S).group(1)
sample_attrs = set(re.findall(r"Attribute\s+`([a-z_]+)`", paragraph))
top_attrs = set(re.findall(r"`/samples`\s+has\s+attribute\s+`([a-z_]+)`", paragraph))
if "samples" not in P:
    errors.append(f"{plain}: no /samples, though its scene asks for snapshots")
else:
    check_group("plain.h5:/samples", P["samples"], {}, top_attrs)
    n = len(P["particles/radius_m"])
    ds = prose_datasets(sample_sets, n)
    for k in sorted(P["samples"]):
        check_group(f"plain.h5:/samples/{k}", P["samples"][k], with_units(ds), sample_attrs)
    if len(P["samples"]) != P["samples"].attrs["count"]:
        errors.append(f"plain.h5: /samples count {P['samples'].attrs['count']} but {len(P['samples'])} snapshots")
for f in (C, B):
    if "samples" in f:
        errors.append(f"{f.filename}: a feeding run has /samples (the page: a feeding run has none)")
for g in ("batches", "profile", "statistics"):
    if g in P:
        errors.append(f"{plain}: a plain run has /{g} (the page: a plain run has none)")

# What each kind of file holds, from the page's first paragraphs.
intro = doc.split("\n## ")[0]
m = re.search(r"a feeding run .*? has (.*?); a plain run", intro, re.S)
feeding_groups = {g.split("/")[1] for g in re.findall(r"`(/[a-z]+)`", m.group(1))} | {"container", "material"}
for f in (C, B):
    if set(f) != feeding_groups:
        errors.append(f"{f.filename}: groups {sorted(f)}, documented {sorted(feeding_groups)}")

# The profile file: its root attributes and groups.
pf_attrs, pf_groups = set(), set()
for header, rows in tables(section("The profile file")):
    for row in rows:
        if row[0].startswith("root attribute"):
            pf_attrs |= set(names(row[0]))
        else:
            pf_groups |= {g.strip("`/").split("/")[0] for g in re.findall(r"`(/[a-z/]+)`", row[0])}
check_group("profile.h5:/", F, {}, pf_attrs)
if set(F) != pf_groups:
    errors.append(f"profile.h5: groups {sorted(F)}, documented {sorted(pf_groups)}")
if text(F.attrs.get("kind")) != "profile":
    errors.append(f"profile.h5: kind {F.attrs.get('kind')!r}, documented 'profile'")

for e in errors:
    print("FAIL:", e, file=sys.stderr)
# The page documents about 130 items across these groups; far fewer means its tables were not found.
if checked < 300:
    print(f"FAIL: only {checked} documented items checked (is the page's layout still the same?)", file=sys.stderr)
    sys.exit(1)
if errors:
    sys.exit(1)
print(f"docs/run-file.md and dem's files agree: {checked} documented items checked, none undocumented")
