#include "measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gsl/gsl_histogram.h>

namespace dem {

double sphere_slab_volume(double zc, double r, double a, double b) {
  const double lo = std::max(a, zc - r) - zc;
  const double hi = std::min(b, zc + r) - zc;
  if (hi <= lo) return 0;
  auto primitive = [r](double u) { return r * r * u - u * u * u / 3.0; };
  return M_PI * (primitive(hi) - primitive(lo));
}

BoundaryForces boundary_forces(const System& s) {
  BoundaryForces b;
  const WallContacts& wc = s.wall_contacts();
  const std::size_t n = s.particles().size();
  for (std::size_t i = 0; i < n; ++i) {
    b.floor_force_z_N += wc.force[WallContacts::Floor][i].z();
    b.wall_force_z_N += wc.force[WallContacts::Cylinder][i].z();
    b.wall_force_normal_N += wc.normal_N[WallContacts::Cylinder][i];
  }
  return b;
}

double max_particle_top(const System& s) {
  const Particles& p = s.particles();
  double top = s.container().floor ? s.container().floor_height_m : std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
  return p.size() == 0 ? 0.0 : top;
}

PackingProfile packing_profile(const System& s, double bin_m) {
  PackingProfile prof;
  prof.bin_m = bin_m;
  const Particles& p = s.particles();
  const double area = s.container().cross_section_m2();
  const double top = max_particle_top(s);
  const auto bins = static_cast<std::size_t>(std::ceil(std::max(top, 0.0) / bin_m));
  prof.packing_fraction.assign(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k) prof.z_bottom_m.push_back(static_cast<double>(k) * bin_m);
  if (area <= 0) return prof;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double z = p.position[i].z(), r = p.radius[i];
    const auto first = static_cast<std::size_t>(std::max(0.0, std::floor((z - r) / bin_m)));
    for (std::size_t k = first; k < bins && static_cast<double>(k) * bin_m < z + r; ++k)
      prof.packing_fraction[k] += sphere_slab_volume(z, r, static_cast<double>(k) * bin_m, static_cast<double>(k + 1) * bin_m);
  }
  for (double& phi : prof.packing_fraction) phi /= area * bin_m;
  return prof;
}

Surface free_surface(const System& s, double d) {
  Surface surf;
  const PackingProfile prof = packing_profile(s, 0.25 * d);
  if (prof.packing_fraction.empty()) return surf;
  const double top = max_particle_top(s);
  double sum = 0;
  int count = 0;
  for (std::size_t k = 0; k < prof.z_bottom_m.size(); ++k) {
    const double z = prof.z_bottom_m[k];
    if (z >= 2 * d && z + prof.bin_m <= top - 3 * d) {
      sum += prof.packing_fraction[k];
      ++count;
    }
  }
  // A pile too shallow for a bulk region: take its densest bin as the bulk value.
  surf.bulk_packing_fraction =
      count > 0 ? sum / count : *std::max_element(prof.packing_fraction.begin(), prof.packing_fraction.end());
  const double half = 0.5 * surf.bulk_packing_fraction;
  // Scan down from the top for the first bin centre that reaches half the bulk value; interpolate.
  surf.height_m = 0;
  for (std::size_t k = prof.packing_fraction.size(); k-- > 0;) {
    if (prof.packing_fraction[k] >= half) {
      const double zc = prof.z_bottom_m[k] + 0.5 * prof.bin_m;
      if (k + 1 < prof.packing_fraction.size()) {
        const double above = prof.packing_fraction[k + 1];
        const double frac = (prof.packing_fraction[k] - half) / (prof.packing_fraction[k] - above);
        surf.height_m = zc + frac * prof.bin_m;
      } else {
        surf.height_m = zc + 0.5 * prof.bin_m;
      }
      break;
    }
  }
  return surf;
}

namespace {

using Tensor = Eigen::Matrix3d;

// Fraction of the segment between heights z1 and z2 that lies in [a, b).
double segment_fraction(double z1, double z2, double a, double b) {
  const double lo = std::min(z1, z2), hi = std::max(z1, z2);
  if (hi - lo < 1e-15) return (lo >= a && lo < b) ? 1.0 : 0.0;
  const double inside = std::min(hi, b) - std::max(lo, a);
  return inside > 0 ? inside / (hi - lo) : 0.0;
}

struct SlabAccumulator {
  Tensor cartesian = Tensor::Zero();
  double rr = 0, tt = 0, rz = 0;
  double volume_m3 = 0;
  double particles = 0, contacts = 0;
  double wall_normal = 0, wall_z = 0;
  double pair_normal_sum = 0, pair_count = 0, pair_sliding = 0;
  double wall_count = 0, wall_sliding = 0;
};

// Adds a contribution tensor T = f (x) l (force index first, as physics.md §6.1) located at x.
void add_tensor(SlabAccumulator& acc, const Tensor& t, const Vec3& x, double weight) {
  acc.cartesian += weight * t;
  const double rho = std::hypot(x.x(), x.y());
  const Vec3 er = rho > 0 ? Vec3(x.x() / rho, x.y() / rho, 0) : Vec3(1, 0, 0);
  const Vec3 et(-er.y(), er.x(), 0);
  const Vec3 ez(0, 0, 1);
  acc.rr += weight * er.dot(t * er);
  acc.tt += weight * et.dot(t * et);
  acc.rz += weight * 0.5 * (er.dot(t * ez) + ez.dot(t * er));
}

}  // namespace

SlabProfile stress_profile(const System& s, double h, const Surface& surface, SlabAssignment assignment) {
  SlabProfile prof;
  prof.assignment = assignment;
  prof.slab_height_m = h;
  prof.surface_height_m = surface.height_m;
  prof.bulk_packing_fraction = surface.bulk_packing_fraction;
  const Particles& p = s.particles();
  const Container& box = s.container();
  const NeighborList& nl = s.neighbors();
  const PairForces& pf = s.pair_forces();
  const WallContacts& wc = s.wall_contacts();
  const double area = box.cross_section_m2();
  const double top = max_particle_top(s);
  const auto slabs = static_cast<std::size_t>(std::max(1.0, std::ceil(top / h)));
  std::vector<SlabAccumulator> acc(slabs);
  auto slab_of = [&](double z) -> long {
    const long k = static_cast<long>(std::floor(z / h));
    return (k >= 0 && k < static_cast<long>(slabs)) ? k : -1;
  };
  auto add_spread = [&](const Tensor& t, const Vec3& from, const Vec3& to, const Vec3& where) {
    // Branch assignment: the contribution is shared among the slabs its branch crosses.
    const long k0 = slab_of(std::min(from.z(), to.z())), k1 = slab_of(std::max(from.z(), to.z()));
    for (long k = std::max(0L, k0 < 0 ? 0L : k0); k <= (k1 < 0 ? static_cast<long>(slabs) - 1 : k1); ++k) {
      const double f = segment_fraction(from.z(), to.z(), static_cast<double>(k) * h, static_cast<double>(k + 1) * h);
      if (f > 0) add_tensor(acc[static_cast<std::size_t>(k)], t, where, f);
    }
  };

  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& xi = p.position[i];
    const long ki = slab_of(xi.z());
    int contacts_i = 0;
    // Pair contacts in which i is the first particle.
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      if (!pf.in_contact[k]) continue;
      const std::uint32_t j = nl.partner[k];
      const Vec3 d = box.minimum_image(p.position[j] - xi);
      const double dist = d.norm();
      const Vec3 n = d / dist;
      const double overlap = p.radius[i] + p.radius[j] - dist;
      const Vec3 xc = xi + (p.radius[i] - 0.5 * overlap) * n;
      const Vec3 xj = xi + d;  // image of j next to i
      const Vec3& f = pf.force_on_i[k];
      const long kc = slab_of(xc.z());
      if (kc >= 0) {
        auto& a = acc[static_cast<std::size_t>(kc)];
        a.pair_normal_sum += pf.normal_N[k];
        a.pair_count += 1;
        a.pair_sliding += pf.sliding[k];
      }
      if (assignment == SlabAssignment::Centre) {
        if (ki >= 0) add_tensor(acc[static_cast<std::size_t>(ki)], f * (xi - xc).transpose(), xi, 1.0);
        const long kj = slab_of(p.position[j].z());
        if (kj >= 0) add_tensor(acc[static_cast<std::size_t>(kj)], (-f) * (xj - xc).transpose(), p.position[j], 1.0);
      } else {
        add_spread(f * (xi - xj).transpose(), xj, xi, xc);
      }
    }
    // Contacts counted per particle: its own row, its reverse entries, its walls.
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) contacts_i += pf.in_contact[k];
    for (std::uint32_t r = nl.reverse_start[i]; r < nl.reverse_start[i + 1]; ++r) contacts_i += pf.in_contact[nl.reverse_pair[r]];
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double overlap = wc.overlap_m[w][i];
      if (overlap <= 0) continue;
      ++contacts_i;
      const Vec3 n = w == WallContacts::Floor ? Vec3(0, 0, -1) : Vec3(xi.x(), xi.y(), 0).normalized();
      const Vec3 xc = xi + (p.radius[i] - overlap) * n;  // on the wall's surface, so the floor's lever is z_i
      const Vec3& f = wc.force[w][i];
      const Tensor t = f * (xi - xc).transpose();
      if (assignment == SlabAssignment::Centre) {
        if (ki >= 0) add_tensor(acc[static_cast<std::size_t>(ki)], t, xi, 1.0);
      } else {
        add_spread(t, xc, xi, xc);
      }
      if (w == WallContacts::Cylinder) {
        const long kc = slab_of(xc.z());
        if (kc >= 0) {
          auto& a = acc[static_cast<std::size_t>(kc)];
          a.wall_normal += wc.normal_N[w][i];
          a.wall_z += f.z();
          a.wall_count += 1;
          a.wall_sliding += wc.sliding[w][i];
        }
      }
    }
    if (ki >= 0) {
      acc[static_cast<std::size_t>(ki)].particles += 1;
      acc[static_cast<std::size_t>(ki)].contacts += contacts_i;
    }
    // Exact volume of the sphere in each slab it crosses.
    const double z = xi.z(), r = p.radius[i];
    for (long k = std::max(0L, static_cast<long>(std::floor((z - r) / h))); k < static_cast<long>(slabs) && static_cast<double>(k) * h < z + r; ++k)
      acc[static_cast<std::size_t>(k)].volume_m3 += sphere_slab_volume(z, r, static_cast<double>(k) * h, static_cast<double>(k + 1) * h);
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double wall_area = box.cylinder() ? 2 * M_PI * box.cylinder_radius_m * h : 0.0;
  const double mu_w = s.settings().wall_material.sliding_friction;
  auto ratio = [nan](double a, double b) { return b != 0 ? a / b : nan; };
  for (std::size_t k = 0; k < slabs; ++k) {
    const SlabAccumulator& a = acc[k];
    const double v = area * h;
    const double zb = static_cast<double>(k) * h;
    prof.z_bottom_m.push_back(zb);
    prof.z_top_m.push_back(zb + h);
    prof.z_centre_m.push_back(zb + 0.5 * h);
    prof.depth_m.push_back(surface.height_m - (zb + 0.5 * h));
    const Tensor sym = 0.5 * (a.cartesian + a.cartesian.transpose()) / v;
    const Tensor anti = 0.5 * (a.cartesian - a.cartesian.transpose()) / v;
    prof.sigma_xx.push_back(sym(0, 0));
    prof.sigma_yy.push_back(sym(1, 1));
    prof.sigma_zz.push_back(sym(2, 2));
    prof.sigma_xy.push_back(sym(0, 1));
    prof.sigma_xz.push_back(sym(0, 2));
    prof.sigma_yz.push_back(sym(1, 2));
    prof.sigma_rr.push_back(a.rr / v);
    prof.sigma_tt.push_back(a.tt / v);
    prof.sigma_rz.push_back(a.rz / v);
    prof.sigma_h.push_back(0.5 * (sym(0, 0) + sym(1, 1)));
    prof.antisymmetric_norm.push_back(anti.norm());
    prof.packing_fraction.push_back(a.volume_m3 / v);
    prof.n_particles.push_back(a.particles);
    prof.coordination.push_back(ratio(a.contacts, a.particles));
    const double pw = wall_area > 0 ? a.wall_normal / wall_area : nan;
    const double tw = wall_area > 0 ? a.wall_z / wall_area : nan;
    prof.wall_pressure_Pa.push_back(pw);
    prof.wall_shear_Pa.push_back(tw);
    prof.k_mean.push_back(ratio(prof.sigma_h.back(), sym(2, 2)));
    prof.k_rr.push_back(ratio(prof.sigma_rr.back(), sym(2, 2)));
    prof.k_wall.push_back(ratio(pw, sym(2, 2)));
    prof.mobilisation.push_back(ratio(tw, mu_w * pw));
    prof.mean_normal_force_N.push_back(ratio(a.pair_normal_sum, a.pair_count));
    prof.sliding_fraction.push_back(ratio(a.pair_sliding, a.pair_count));
    prof.wall_sliding_fraction.push_back(ratio(a.wall_sliding, a.wall_count));
  }
  return prof;
}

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
// Log-binned probability density of f/<f> (bins from 1e-3 to 1e1), written with its bin edges.
void write_force_pdf(h5::Group& g, const std::string& name, const std::vector<double>& forces) {
  constexpr std::size_t kBins = 32;
  std::vector<double> edges(kBins + 1);
  for (std::size_t b = 0; b <= kBins; ++b) edges[b] = std::pow(10.0, -3.0 + 4.0 * static_cast<double>(b) / kBins);
  gsl_histogram* hist = gsl_histogram_alloc(kBins);
  gsl_histogram_set_ranges(hist, edges.data(), kBins + 1);
  double mean = 0;
  for (double f : forces) mean += f;
  mean = forces.empty() ? 0 : mean / static_cast<double>(forces.size());
  double below = 0;
  for (double f : forces) {
    gsl_histogram_increment(hist, f / mean);
    below += f < mean ? 1 : 0;
  }
  std::vector<double> pdf(kBins);
  for (std::size_t b = 0; b < kBins; ++b) {
    const double width = edges[b + 1] - edges[b];
    pdf[b] = forces.empty() ? 0 : gsl_histogram_get(hist, b) / (static_cast<double>(forces.size()) * width);
  }
  gsl_histogram_free(hist);
  h5::Group sub = g.create_group(name);
  sub.write("pdf", pdf);
  sub.set_attribute("count", static_cast<std::int64_t>(forces.size()));
  sub.set_attribute("mean_normal_force_N", mean);
  sub.set_attribute("fraction_below_mean", forces.empty() ? 0.0 : below / static_cast<double>(forces.size()));
  if (!g.has("bin_edges")) g.write("bin_edges", edges);
}
}  // namespace

void write_contact_statistics(h5::Group& g, const System& s, const Surface& surface, double d) {
  const Particles& p = s.particles();
  const NeighborList& nl = s.neighbors();
  const PairForces& pf = s.pair_forces();
  const WallContacts& wc = s.wall_contacts();
  // Interior bands: four equal depth bands between 2 d below the surface and 2 d above the floor.
  constexpr int kBands = 4;
  const double z_lo = 2 * d, z_hi = surface.height_m - 2 * d;
  std::vector<double> band[kBands], floor_forces, wall_forces;
  const double band_h = (z_hi - z_lo) / kBands;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      if (!pf.in_contact[k] || pf.normal_N[k] <= 0) continue;
      const double z = 0.5 * (p.position[i].z() + p.position[nl.partner[k]].z());
      if (band_h <= 0 || z < z_lo || z >= z_hi) continue;
      band[std::min(kBands - 1, static_cast<int>((z - z_lo) / band_h))].push_back(pf.normal_N[k]);
    }
    if (wc.normal_N[WallContacts::Floor][i] > 0) floor_forces.push_back(wc.normal_N[WallContacts::Floor][i]);
    if (wc.normal_N[WallContacts::Cylinder][i] > 0) wall_forces.push_back(wc.normal_N[WallContacts::Cylinder][i]);
  }
  for (int b = 0; b < kBands; ++b) {
    const std::string name = "interior_band_" + std::to_string(b);
    write_force_pdf(g, name, band[b]);
    h5::Group sub = g.open_group(name);
    // Depth below the free surface of the band's top and bottom (band 0 is the deepest).
    sub.set_attribute("depth_top_m", surface.height_m - (z_lo + (b + 1) * band_h));
    sub.set_attribute("depth_bottom_m", surface.height_m - (z_lo + b * band_h));
  }
  write_force_pdf(g, "floor", floor_forces);
  write_force_pdf(g, "side_wall", wall_forces);
}

}  // namespace dem
