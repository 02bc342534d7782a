#!/usr/bin/env bash
# dem run writes RUN.xdmf beside RUN.h5: every DataItem it names must exist in the HDF5 file with the stated
# dimensions, the time series must list the samples at their times, and the per-particle stress must be
# right: a sphere resting on the floor (V4) carries sigma_zz = m g (R - delta) / (4/3 pi R^3) (the only
# contact: force m g upward, lever from the contact point on the floor to the centre, R - delta).
set -euo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/xdmf"
rm -rf "$dir" && mkdir -p "$dir"
dem="$BUILD_DIR/src/app/dem"
"$dem" run tests/scenes/v4_static_overlap.yaml --out "$dir/rest.h5" --threads 1 --quiet \
  --set "output.sample_times=[0, 0.1, 0.2]"
[ -f "$dir/rest.xdmf" ] || { echo "no rest.xdmf written"; exit 1; }
/usr/bin/python3 - "$dir" <<'PY'
import math, sys, xml.etree.ElementTree as ET
import h5py
d = sys.argv[1]
tree = ET.parse(f"{d}/rest.xdmf")
errors = []
with h5py.File(f"{d}/rest.h5") as f:
    for item in tree.iter("DataItem"):
        name, path = item.text.split(":")
        dims = tuple(int(x) for x in item.get("Dimensions").split())
        if name != "rest.h5" or path not in f:
            errors.append(f"DataItem {item.text} does not exist")
        elif f[path].shape != dims:
            errors.append(f"{path}: shape {f[path].shape} but Dimensions {dims}")
    times = [float(t.get("Value")) for t in tree.iter("Time")]
    stored = sorted(float(f["samples"][k].attrs["time_s"]) for k in f["samples"])
    if len(times) != 3 or any(abs(a - b) > 1e-12 for a, b in zip(times, stored)):
        errors.append(f"time series {times}, samples at {stored}")
    m = f["particles/mass_kg"][0]
    r = f["particles/radius_m"][0]
    z = f["particles/position_m"][0, 2]
    g = f["material"].attrs["gravity_m_s2"]
    szz = f["particles/stress_Pa"][0, 8]
    expected = m * g * z / (4.0 / 3.0 * math.pi * r ** 3)  # lever R - delta is the centre height z
    # At rest the floor force equals m g to 1e-6 (V4); the lever is exact: 1e-5 covers both.
    if abs(szz - expected) > 1e-5 * expected:
        errors.append(f"particle sigma_zz {szz} Pa, expected m g z / V = {expected} Pa")
print("\n".join(errors) or "xdmf: every DataItem resolves; particle stress matches m g (R - delta) / V")
sys.exit(1 if errors else 0)
PY
# A run that replaces RUN.h5 removes the older RUN.xdmf when it starts (it described the file removed; an
# interrupted run left it beside nothing, or beside a new run it does not describe), and --no-xdmf (the
# pipeline's runs, where Snakemake must know every file) writes none.
echo stale > "$dir/rest.xdmf"
"$dem" run tests/scenes/v4_static_overlap.yaml --out "$dir/rest.h5" --threads 1 --quiet --no-xdmf
[ -f "$dir/rest.h5" ] || { echo "dem run --no-xdmf: no rest.h5"; exit 1; }
[ ! -e "$dir/rest.xdmf" ] || { echo "dem run --no-xdmf left rest.xdmf: $(head -c 200 "$dir/rest.xdmf")"; exit 1; }
"$dem" xdmf "$dir/rest.h5" > /dev/null
[ -f "$dir/rest.xdmf" ] || { echo "dem xdmf wrote no rest.xdmf"; exit 1; }
echo "xdmf: dem run --no-xdmf removed the stale description and wrote none; dem xdmf writes it"
