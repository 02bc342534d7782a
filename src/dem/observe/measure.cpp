#include "observe/measure.hpp"

#include "boundary/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <gsl/gsl_errno.h>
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
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.position[i].z() + p.radius[i]);
  return top;
}

double max_particle_top(const Snapshot& s) {
  double top = 0;
  for (std::size_t i = 0; i < s.position.size(); ++i) top = std::max(top, s.position[i].z() + s.radius[i]);
  return top;
}

PackingProfile packing_profile(const Snapshot& s, double bin_m) {
  PackingProfile prof;
  prof.bin_m = bin_m;
  const double area = s.container.cross_section_m2();
  const double top = max_particle_top(s);
  const auto bins = static_cast<std::size_t>(std::ceil(top / bin_m));
  prof.packing_fraction.assign(bins, 0.0);
  for (std::size_t k = 0; k < bins; ++k) prof.z_bottom_m.push_back(static_cast<double>(k) * bin_m);
  if (area <= 0) return prof;
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const double z = s.position[i].z(), r = s.radius[i];
    const auto first = static_cast<std::size_t>(std::max(0.0, std::floor((z - r) / bin_m)));
    for (std::size_t k = first; k < bins && static_cast<double>(k) * bin_m < z + r; ++k)
      prof.packing_fraction[k] +=
          sphere_slab_volume(z, r, static_cast<double>(k) * bin_m, static_cast<double>(k + 1) * bin_m);
  }
  for (double& phi : prof.packing_fraction) phi /= area * bin_m;
  return prof;
}

Surface free_surface(const Snapshot& s, double d) {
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
  // Scan down from the top for the first bin that reaches half the bulk value; interpolate between bin centres.
  for (std::size_t k = prof.packing_fraction.size(); k-- > 0;) {
    if (prof.packing_fraction[k] >= half) {
      const double zc = prof.z_bottom_m[k] + 0.5 * prof.bin_m;
      if (k + 1 < prof.packing_fraction.size()) {
        const double above = prof.packing_fraction[k + 1];
        surf.height_m = zc + (prof.packing_fraction[k] - half) / (prof.packing_fraction[k] - above) * prof.bin_m;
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

struct SlabAccumulator {
  Tensor cartesian = Tensor::Zero();
  double rr = 0, tt = 0, rz = 0;
  double volume_m3 = 0;
  double particles = 0, contacts = 0, pair_contacts = 0;
  double wall_normal = 0, wall_z = 0;
  double pair_normal_sum = 0, pair_count = 0, pair_sliding = 0;
  double wall_count = 0, wall_sliding = 0;
};

// Adds weight * T, T = f (x) l (force index first, docs/physics.md §6.1), with cylindrical components taken
// with the radial direction at x (docs/physics.md §6.3).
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

SlabProfile stress_profile(const Snapshot& s, double h, const Surface& surface, SlabAssignment assignment) {
  SlabProfile prof;
  prof.assignment = assignment;
  prof.slab_height_m = h;
  prof.surface_height_m = surface.height_m;
  prof.bulk_packing_fraction = surface.bulk_packing_fraction;
  const Container& box = s.container;
  const double area = box.cross_section_m2();
  const double top = max_particle_top(s);
  const auto slabs = static_cast<std::size_t>(std::max(1.0, std::ceil(top / h)));
  std::vector<SlabAccumulator> acc(slabs);
  auto slab_of = [&](double z) -> long {
    const long k = static_cast<long>(std::floor(z / h));
    return (k >= 0 && k < static_cast<long>(slabs)) ? k : -1;
  };
  auto slab = [&](long k) -> SlabAccumulator& { return acc[static_cast<std::size_t>(k)]; };
  // Branch assignment: the contribution is shared among the slabs its branch crosses, by length. The slabs of
  // the ends are those of slab_of (floor(z/h)), and the pieces between them end at the faces k h, so that the
  // fractions sum to 1: a horizontal branch (every side-wall branch, and pairs side by side) lies in its end's
  // slab whole. (Testing the segment against the computed faces [k h, (k+1) h) instead lost such a branch
  // whole wherever z/h rounded across a face: z = 0.102 m, h = 6 mm gave floor(z/h) = 17 but z < 17 h =
  // 0.10200000000000001 m, so slab 17 refused it and slab 16 was never asked.)
  auto add_spread = [&](const Tensor& t, const Vec3& from, const Vec3& to, const Vec3& where) {
    const double z1 = std::min(from.z(), to.z()), z2 = std::max(from.z(), to.z());
    const long first = static_cast<long>(std::floor(z1 / h)), last = static_cast<long>(std::floor(z2 / h));
    if (first == last || z2 - z1 < 1e-15) {
      if (first >= 0 && first < static_cast<long>(slabs)) add_tensor(slab(first), t, where, 1.0);
      return;
    }
    for (long k = std::max(0L, first); k <= std::min(static_cast<long>(slabs) - 1, last); ++k) {
      const double lower = k == first ? z1 : static_cast<double>(k) * h;
      const double upper = k == last ? z2 : static_cast<double>(k + 1) * h;
      const double f = (upper - lower) / (z2 - z1);
      if (f > 0) add_tensor(slab(k), t, where, f);
    }
  };

  std::vector<int> contacts_of(s.position.size(), 0), pair_contacts_of(s.position.size(), 0);
  for (const ContactRecord& c : s.contacts) {
    const Vec3& xi = s.position[static_cast<std::size_t>(c.i)];
    const long ki = slab_of(xi.z());
    const long kc = slab_of(c.point.z());
    ++contacts_of[static_cast<std::size_t>(c.i)];
    if (!c.is_wall()) {
      ++contacts_of[static_cast<std::size_t>(c.j)];
      ++pair_contacts_of[static_cast<std::size_t>(c.i)];
      ++pair_contacts_of[static_cast<std::size_t>(c.j)];
      const double ri = s.radius[static_cast<std::size_t>(c.i)], rj = s.radius[static_cast<std::size_t>(c.j)];
      const Vec3 xj = xi + (ri + rj - c.overlap_m) * c.normal;  // image of j next to i
      if (kc >= 0) {
        slab(kc).pair_normal_sum += c.normal_force_N;
        slab(kc).pair_count += 1;
        slab(kc).pair_sliding += c.sliding ? 1 : 0;
      }
      if (assignment == SlabAssignment::Centre) {
        if (ki >= 0) add_tensor(slab(ki), c.force * (xi - c.point).transpose(), xi, 1.0);
        const Vec3& xj_own = s.position[static_cast<std::size_t>(c.j)];
        const long kj = slab_of(xj_own.z());
        if (kj >= 0) add_tensor(slab(kj), (-c.force) * (xj - c.point).transpose(), xj_own, 1.0);
      } else {
        add_spread(c.force * (xi - xj).transpose(), xj, xi, c.point);
      }
      continue;
    }
    const Tensor t = c.force * (xi - c.point).transpose();
    if (assignment == SlabAssignment::Centre) {
      if (ki >= 0) add_tensor(slab(ki), t, xi, 1.0);
    } else {
      add_spread(t, c.point, xi, c.point);
    }
    if (c.j == ContactRecord::kSideWall && kc >= 0) {
      slab(kc).wall_normal += c.normal_force_N;
      slab(kc).wall_z += c.force.z();
      slab(kc).wall_count += 1;
      slab(kc).wall_sliding += c.sliding ? 1 : 0;
    }
  }
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    const double z = s.position[i].z(), r = s.radius[i];
    const long ki = slab_of(z);
    if (ki >= 0) {
      slab(ki).particles += 1;
      slab(ki).contacts += contacts_of[i];
      slab(ki).pair_contacts += pair_contacts_of[i];
    }
    // Exact volume of the sphere in each slab it crosses.
    for (long k = std::max(0L, static_cast<long>(std::floor((z - r) / h)));
         k < static_cast<long>(slabs) && static_cast<double>(k) * h < z + r; ++k)
      slab(k).volume_m3 += sphere_slab_volume(z, r, static_cast<double>(k) * h, static_cast<double>(k + 1) * h);
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double wall_area = box.cylinder() ? CylinderWall::of(box).lateral_area(h) : 0.0;
  const double mu_w = s.wall_friction;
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
    prof.pair_coordination.push_back(ratio(a.pair_contacts, a.particles));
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

std::vector<Eigen::Matrix3d> particle_stress(const Snapshot& s) {
  std::vector<Eigen::Matrix3d> stress(s.position.size(), Eigen::Matrix3d::Zero());
  for (const ContactRecord& c : s.contacts) {
    const auto i = static_cast<std::size_t>(c.i);
    const Vec3& xi = s.position[i];
    stress[i] += c.force * (xi - c.point).transpose();
    if (!c.is_wall()) {
      const auto j = static_cast<std::size_t>(c.j);
      const Vec3 xj = xi + (s.radius[i] + s.radius[j] - c.overlap_m) * c.normal;  // image of j next to i
      stress[j] += (-c.force) * (xj - c.point).transpose();
    }
  }
  for (std::size_t i = 0; i < stress.size(); ++i) {
    const double volume = 4.0 / 3.0 * M_PI * s.radius[i] * s.radius[i] * s.radius[i];
    // From a copy: Eigen evaluates "m = m + m.transpose()" in place, element by element, so the upper
    // triangle was summed with the lower one already overwritten (sigma_xy came out ~1e10 Pa).
    const Eigen::Matrix3d sum = stress[i];
    stress[i] = 0.5 * (sum + sum.transpose()) / volume;
  }
  return stress;
}

namespace {
// Log-spaced bins of f/<f> from 1e-3 to 1e1, so that both the weak network (f << 1) and the exponential tail
// of P(f) (docs/physics.md §8) get bins.
constexpr std::size_t kForcePdfBins = 32;
}  // namespace

std::vector<double> force_pdf_bin_edges() {
  std::vector<double> edges(kForcePdfBins + 1);
  for (std::size_t b = 0; b <= kForcePdfBins; ++b)
    edges[b] = std::pow(10.0, -3.0 + 4.0 * static_cast<double>(b) / kForcePdfBins);
  return edges;
}

ForcePdf force_pdf(const std::vector<double>& forces) {
  const std::vector<double> edges = force_pdf_bin_edges();
  gsl_histogram* hist = gsl_histogram_alloc(kForcePdfBins);
  gsl_histogram_set_ranges(hist, edges.data(), kForcePdfBins + 1);
  double mean = 0;
  for (double f : forces) mean += f;
  mean = forces.empty() ? 0 : mean / static_cast<double>(forces.size());
  double below = 0;
  ForcePdf result;
  for (double f : forces) {
    // Outside [edges[0], edges[n]) GSL adds to no bin and says so (GSL_EDOM): count which side.
    const double x = f / mean;
    if (gsl_histogram_increment(hist, x) != GSL_SUCCESS) ++(x < edges.front() ? result.underflow : result.overflow);
    below += f < mean ? 1 : 0;
  }
  result.pdf.resize(kForcePdfBins);
  for (std::size_t b = 0; b < kForcePdfBins; ++b) {
    const double width = edges[b + 1] - edges[b];
    result.pdf[b] = forces.empty() ? 0 : gsl_histogram_get(hist, b) / (static_cast<double>(forces.size()) * width);
  }
  gsl_histogram_free(hist);
  result.count = static_cast<std::int64_t>(forces.size());
  result.mean_normal_force_N = mean;
  result.fraction_below_mean = forces.empty() ? 0.0 : below / static_cast<double>(forces.size());
  return result;
}

ContactStatistics contact_statistics(const Snapshot& s, const Surface& surface, double d) {
  // Interior bands: equal depth bands between 2 d above the floor and 2 d below the surface.
  constexpr int kBands = ContactStatistics::kInteriorBands;
  const double z_lo = 2 * d, z_hi = surface.height_m - 2 * d;
  const double band_h = (z_hi - z_lo) / kBands;
  std::vector<double> band[kBands], floor_forces, wall_forces;
  for (const ContactRecord& c : s.contacts) {
    if (c.normal_force_N <= 0) continue;
    if (c.j == ContactRecord::kFloor) {
      floor_forces.push_back(c.normal_force_N);
    } else if (c.j == ContactRecord::kSideWall) {
      wall_forces.push_back(c.normal_force_N);
    } else if (band_h > 0 && c.point.z() >= z_lo && c.point.z() < z_hi) {
      band[std::min(kBands - 1, static_cast<int>((c.point.z() - z_lo) / band_h))].push_back(c.normal_force_N);
    }
  }
  ContactStatistics stats;
  stats.bin_edges = force_pdf_bin_edges();
  for (int b = 0; b < kBands; ++b) {
    ForceBand& out = stats.interior_bands[static_cast<std::size_t>(b)];
    out.pdf = force_pdf(band[b]);
    // Depth below the free surface of the band's top and bottom (band 0 is the deepest).
    out.depth_top_m = surface.height_m - (z_lo + (b + 1) * band_h);
    out.depth_bottom_m = surface.height_m - (z_lo + b * band_h);
  }
  stats.floor = force_pdf(floor_forces);
  stats.side_wall = force_pdf(wall_forces);
  return stats;
}

PackingMeasurements packing_measurements(const Snapshot& snapshot, double slab_height_m, double d) {
  PackingMeasurements m;
  m.surface = free_surface(snapshot, d);
  m.centre = stress_profile(snapshot, slab_height_m, m.surface, SlabAssignment::Centre);
  m.branch = stress_profile(snapshot, slab_height_m, m.surface, SlabAssignment::Branch);
  m.statistics = contact_statistics(snapshot, m.surface, d);
  return m;
}

std::string slab_taller_than_packing_warning(const std::string& key, double slab_height_m, double surface_height_m,
                                             double particle_diameter_m) {
  if (!(slab_height_m > surface_height_m)) return {};
  std::ostringstream o;
  o << key << " = " << slab_height_m << " m is taller than the packing (free surface at " << surface_height_m
    << " m): no slab lies wholly below the surface, so the profile's packing fraction and stresses are averages over "
    << "empty space above the packing too (the paper's slabs are 3 d = " << 3 * particle_diameter_m << " m)";
  return o.str();
}

}  // namespace dem
