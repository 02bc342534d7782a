#!/usr/bin/env bash
# janssen-fit on a real run file written by dem: a small silo (D = 6 d, 600 spheres in 6 batches).
# Checks that the fit succeeds, reads what the run file says (the fixed weight density must be
# rho_p * phi_bulk * g of that file, computed here independently with h5py), and gives a saturation stress
# consistent with the measured bottom stresses (the Janssen curve rises monotonically to sigma_sat and passes
# close to the last point, so sigma_sat cannot be far below the last measured bottom stress).
set -euo pipefail
cd "$SOURCE_DIR"
dir="$WORK_DIR/fit-real"
rm -rf "$dir" && mkdir -p "$dir"
"$BUILD_DIR/src/app/dem" run scenes/demo-silo.yaml --out "$dir/run.h5" --threads 1 --quiet \
  --set container.diameter=0.012 --set feeding.particles=600 --set feeding.batches=6
"$BUILD_DIR/src/fit/janssen-fit" case --name small_silo --out "$dir" "$dir/run.h5"
"$BUILD_DIR/src/fit/janssen-fit" study --out "$dir/study" "$dir/small_silo.json"
/usr/bin/python3 - "$dir" <<'PY'
import json, sys
import h5py
d = sys.argv[1]
fit = json.load(open(f"{d}/small_silo.json"))
with h5py.File(f"{d}/run.h5") as f:
    rho_p = f["material"].attrs["particle_density_kg_m3"]
    g = f["material"].attrs["gravity_m_s2"]
    phi = f["profile/branch"].attrs["bulk_packing_fraction"]
    last_bottom = f["batches/bottom_stress_Pa"][-1]
    n_batches = len(f["batches/index"])
janssen = fit["repeats"][0]["fits"]["bottom"]["janssen"]
gamma = janssen["estimates"]["weight_density_Pa_m"]["value"]
sat = janssen["estimates"]["saturation_stress_Pa"]["value"]
errors = []
if not fit["converged"]:
    errors.append("fit did not converge")
if abs(gamma - rho_p * phi * g) > 1e-9 * gamma:  # the same three numbers multiplied: round-off only
    errors.append(f"weight density {gamma} != rho_p phi g = {rho_p * phi * g}")
if fit["repeats"][0]["n_batches"] != n_batches:
    errors.append("batch count differs from the run file")
if not sat > 0.8 * last_bottom:
    errors.append(f"sigma_sat {sat} far below the last bottom stress {last_bottom}")
macros = open(f"{d}/study/macros.tex").read()
if "\\BottomJanssenSatStressCaseSmallSilo" not in macros:
    errors.append("no macro for the case")
print("\n".join(errors) or f"fit of a real run: sigma_sat = {sat:.0f} Pa, last bottom stress {last_bottom:.0f} Pa")
sys.exit(1 if errors else 0)
PY
