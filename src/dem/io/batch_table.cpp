#include "io/batch_table.hpp"

namespace dem {

void write_batches(h5::Group& g, const std::vector<BatchRecord>& rows) {
  auto column = [&](const char* name, const char* unit, auto get) {
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(get(r));
    g.write(name, v);
    g.set_dataset_attribute(name, "unit", unit);
  };
  auto int_column = [&](const char* name, auto get) {
    std::vector<std::int64_t> v;
    for (const auto& r : rows) v.push_back(get(r));
    g.write(name, v);
    g.set_dataset_attribute(name, "unit", "1");
  };
  std::vector<std::int64_t> index(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) index[k] = static_cast<std::int64_t>(k);
  g.write("index", index);
  g.set_dataset_attribute("index", "unit", "1");
  column("time_s", "s", [](const BatchRecord& r) { return r.time_s; });
  int_column("n_particles", [](const BatchRecord& r) { return r.n_particles; });
  column("mass_kg", "kg", [](const BatchRecord& r) { return r.mass_kg; });
  column("fill_height_m", "m", [](const BatchRecord& r) { return r.fill_height_m; });
  column("max_top_m", "m", [](const BatchRecord& r) { return r.max_top_m; });
  column("bottom_force_z_N", "N", [](const BatchRecord& r) { return r.bottom_force_z_N; });
  column("bottom_stress_Pa", "Pa", [](const BatchRecord& r) { return r.bottom_stress_Pa; });
  column("wall_force_z_N", "N", [](const BatchRecord& r) { return r.wall_force_z_N; });
  column("wall_force_normal_N", "N", [](const BatchRecord& r) { return r.wall_force_normal_N; });
  column("kinetic_energy_J", "J", [](const BatchRecord& r) { return r.kinetic_energy_J; });
  int_column("settled", [](const BatchRecord& r) { return r.settled; });
  column("settle_time_s", "s", [](const BatchRecord& r) { return r.settle_time_s; });
}

std::vector<BatchRecord> read_batches(const h5::Group& g) {
  const auto t = g.read_doubles("time_s");
  const auto n = g.read_ints("n_particles");
  const auto mass = g.read_doubles("mass_kg"), fill = g.read_doubles("fill_height_m"), top = g.read_doubles("max_top_m");
  const auto bf = g.read_doubles("bottom_force_z_N"), bs = g.read_doubles("bottom_stress_Pa");
  const auto wz = g.read_doubles("wall_force_z_N"), wn = g.read_doubles("wall_force_normal_N");
  const auto ke = g.read_doubles("kinetic_energy_J"), st = g.read_doubles("settle_time_s");
  const auto settled = g.read_ints("settled");
  std::vector<BatchRecord> rows(t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    rows[k] = {t[k], n[k], mass[k], fill[k], top[k], bf[k], bs[k], wz[k], wn[k], ke[k], st[k], settled[k]};
  return rows;
}

}  // namespace dem
