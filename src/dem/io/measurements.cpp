#include "io/measurements.hpp"

#include <string>

namespace dem {

void write_profile(h5::Group& g, const SlabProfile& prof) {
  g.set_attribute("slab_height_m", prof.slab_height_m);
  g.set_attribute("surface_height_m", prof.surface_height_m);
  g.set_attribute("bulk_packing_fraction", prof.bulk_packing_fraction);
  g.set_attribute("assignment", prof.assignment == SlabAssignment::Centre ? "centre" : "branch");
  auto put = [&](const char* name, const std::vector<double>& v, const char* unit) {
    g.write(name, v);
    g.set_dataset_attribute(name, "unit", unit);
  };
  put("z_bottom_m", prof.z_bottom_m, "m");
  put("z_top_m", prof.z_top_m, "m");
  put("z_centre_m", prof.z_centre_m, "m");
  put("depth_m", prof.depth_m, "m");
  put("sigma_xx_Pa", prof.sigma_xx, "Pa");
  put("sigma_yy_Pa", prof.sigma_yy, "Pa");
  put("sigma_zz_Pa", prof.sigma_zz, "Pa");
  put("sigma_xy_Pa", prof.sigma_xy, "Pa");
  put("sigma_xz_Pa", prof.sigma_xz, "Pa");
  put("sigma_yz_Pa", prof.sigma_yz, "Pa");
  put("sigma_rr_Pa", prof.sigma_rr, "Pa");
  put("sigma_tt_Pa", prof.sigma_tt, "Pa");
  put("sigma_rz_Pa", prof.sigma_rz, "Pa");
  put("sigma_h_Pa", prof.sigma_h, "Pa");
  put("antisymmetric_norm_Pa", prof.antisymmetric_norm, "Pa");
  put("packing_fraction", prof.packing_fraction, "1");
  put("coordination", prof.coordination, "1");
  put("pair_coordination", prof.pair_coordination, "1");
  put("n_particles", prof.n_particles, "1");
  put("wall_pressure_Pa", prof.wall_pressure_Pa, "Pa");
  put("wall_shear_Pa", prof.wall_shear_Pa, "Pa");
  put("k_mean", prof.k_mean, "1");
  put("k_rr", prof.k_rr, "1");
  put("k_wall", prof.k_wall, "1");
  put("mobilisation", prof.mobilisation, "1");
  put("mean_normal_force_N", prof.mean_normal_force_N, "N");
  put("sliding_fraction", prof.sliding_fraction, "1");
  put("wall_sliding_fraction", prof.wall_sliding_fraction, "1");
}

namespace {
// The group layout of one distribution; the bin edges, shared by all, are written once by the caller.
void write_force_pdf(h5::Group& g, const std::string& name, const ForcePdf& pdf) {
  h5::Group sub = g.create_group(name);
  sub.write("pdf", pdf.pdf);
  sub.set_dataset_attribute("pdf", "unit", "1");
  sub.set_attribute("count", pdf.count);
  sub.set_attribute("underflow", pdf.underflow);
  sub.set_attribute("overflow", pdf.overflow);
  sub.set_attribute("mean_normal_force_N", pdf.mean_normal_force_N);
  sub.set_attribute("fraction_below_mean", pdf.fraction_below_mean);
}
}  // namespace

void write_contact_statistics(h5::Group& g, const ContactStatistics& stats) {
  for (int b = 0; b < ContactStatistics::kInteriorBands; ++b) {
    const ForceBand& band = stats.interior_bands[static_cast<std::size_t>(b)];
    const std::string name = "interior_band_" + std::to_string(b);
    write_force_pdf(g, name, band.pdf);
    if (b == 0) {  // where the layout has always written it
      g.write("bin_edges", stats.bin_edges);
      g.set_dataset_attribute("bin_edges", "unit", "1");
    }
    h5::Group sub = g.open_group(name);
    sub.set_attribute("depth_top_m", band.depth_top_m);
    sub.set_attribute("depth_bottom_m", band.depth_bottom_m);
  }
  write_force_pdf(g, "floor", stats.floor);
  write_force_pdf(g, "side_wall", stats.side_wall);
}

void write_packing_measurements(h5::Group& root, const PackingMeasurements& m) {
  root.remove("profile");
  root.remove("statistics");
  h5::Group profile = root.create_group("profile");
  {
    h5::Group g = profile.create_group("centre");
    write_profile(g, m.centre);
  }
  {
    h5::Group g = profile.create_group("branch");
    write_profile(g, m.branch);
  }
  h5::Group stats = root.create_group("statistics");
  write_contact_statistics(stats, m.statistics);
}

}  // namespace dem
