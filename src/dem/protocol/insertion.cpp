#include "protocol/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

#include "observe/measure.hpp"

namespace dem {

Rng make_rng(std::uint64_t seed) {
  Rng r(gsl_rng_alloc(gsl_rng_mt19937));
  seed_rng(r.get(), seed);
  return r;
}

void seed_rng(gsl_rng* rng, std::uint64_t seed) { gsl_rng_set(rng, static_cast<unsigned long>(seed)); }

// Places `count` spheres at random, without overlaps, in a region of the container's cross-section whose
// bottom lies `insertion_gap` above the highest particle top, so nothing overlaps the pile either. The region
// is as tall as the batch needs at the scene's insertion packing; when a sphere cannot be placed after many
// tries the region grows upward (more layers).
//
// The constants below (the least height 2.5 r_max, 500 tries, growth by 1.25) have no recorded reason: they
// came with the first version of the protocol (commit 23e59b8). What they do: the least height must exceed
// 2 r_max (a centre's range of heights is the region's height less 2r) and 2.5 r_max makes it one layer with
// room to spare; a batch smaller than that layer holds at insertion_packing gets it whatever the key. A sphere
// whose tries each succeed with probability p fails 500 in a row with probability (1 - p)^500: 0.7% at p = 1%,
// 8% at 0.5%, so the region grows once the free room for a centre is down to about 1% of the region, as random
// sequential addition crowds (well before it jams at a packing of 0.38). Growing by a factor keeps the number
// of growths logarithmic; a batch that grew k times packs at insertion_packing / 1.25^k, which caps what the
// key can reach near 0.25 (docs/scene.md, feeding.insertion_packing). They fix the draws, and so every
// recorded run: changing them changes every packing.
void insert_batch(System& system, const Scene& scene, gsl_rng* rng, std::size_t count) {
  const Container& box = system.container();
  const double d = scene.particle_diameter_m;
  const double r_max = 0.5 * d * (1 + scene.diameter_spread);
  const double base = max_particle_top(system) + scene.feeding.insertion_gap_m;
  // The mean sphere volume of the batch's diameter distribution, uniform in d(1 +- spread): the mean of
  // (1 + s u)^3 over u uniform in [-1, 1] is 1 + s^2 (the odd moments vanish, <u^2> = 1/3). With d^3 alone a
  // spread of 0.5 packed the cloud at 1.25 times feeding.insertion_packing, 0.9 at 1.81 (above 0.5, where
  // the region had to grow by trial and error). Exactly d^3 for equal spheres.
  const double spread = scene.diameter_spread;
  const double mean_volume = M_PI / 6.0 * d * d * d * (1 + spread * spread);
  double height = std::max(2.5 * r_max, static_cast<double>(count) * mean_volume /
                                             (box.cross_section_m2() * scene.feeding.packing_of_insertion));
  const double cell = 2 * r_max;
  const bool periodic = box.periodic();
  const int nx = periodic ? std::max(1, static_cast<int>(std::floor(box.period_m.x() / cell))) : 0;
  const int ny = periodic ? std::max(1, static_cast<int>(std::floor(box.period_m.y() / cell))) : 0;
  auto cell_index = [&](const Vec3& x, int& ix, int& iy, int& iz) {
    if (periodic) {
      ix = static_cast<int>(std::floor((x.x() + 0.5 * box.period_m.x()) / box.period_m.x() * nx)) % nx;
      iy = static_cast<int>(std::floor((x.y() + 0.5 * box.period_m.y()) / box.period_m.y() * ny)) % ny;
    } else {
      ix = static_cast<int>(std::floor(x.x() / cell));
      iy = static_cast<int>(std::floor(x.y() / cell));
    }
    iz = static_cast<int>(std::floor((x.z() - base) / cell));
  };
  auto key = [](int ix, int iy, int iz) {
    return (static_cast<std::int64_t>(ix) + (1 << 20)) | ((static_cast<std::int64_t>(iy) + (1 << 20)) << 21) |
           ((static_cast<std::int64_t>(iz) + (1 << 20)) << 42);
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  std::vector<Vec3> placed;
  std::vector<double> radii;
  placed.reserve(count);
  for (std::size_t q = 0; q < count; ++q) {
    const double r = 0.5 * d * (1 + spread * (2 * gsl_rng_uniform(rng) - 1));
    for (int attempt = 0;; ++attempt) {
      if (attempt > 0 && attempt % 500 == 0) height *= 1.25;  // crowded: add room above
      Vec3 x;
      if (box.cylinder()) {
        const double reach = box.cylinder_radius_m - r;
        const double rho = reach * std::sqrt(gsl_rng_uniform(rng));
        const double theta = 2 * M_PI * gsl_rng_uniform(rng);
        x = Vec3(rho * std::cos(theta), rho * std::sin(theta), 0);
      } else {
        x = Vec3((gsl_rng_uniform(rng) - 0.5) * box.period_m.x(), (gsl_rng_uniform(rng) - 0.5) * box.period_m.y(), 0);
      }
      x.z() = base + r + (height - 2 * r) * gsl_rng_uniform(rng);
      int ix, iy, iz;
      cell_index(x, ix, iy, iz);
      bool free = true;
      for (int dz = -1; dz <= 1 && free; ++dz)
        for (int dy = -1; dy <= 1 && free; ++dy)
          for (int dx = -1; dx <= 1 && free; ++dx) {
            int cx = ix + dx, cy = iy + dy;
            if (periodic) {
              cx = (cx + nx) % nx;
              cy = (cy + ny) % ny;
            }
            auto it = grid.find(key(cx, cy, iz + dz));
            if (it == grid.end()) continue;
            for (std::size_t other : it->second) {
              const Vec3 sep = box.minimum_image(placed[other] - x);
              const double reach = r + radii[other];
              if (sep.squaredNorm() < reach * reach) {
                free = false;
                break;
              }
            }
          }
      if (!free) continue;
      grid[key(ix, iy, iz)].push_back(placed.size());
      placed.push_back(x);
      radii.push_back(r);
      break;
    }
  }
  // Add the batch in spatial order (layers of one cell from the bottom, rows in y, then x), not in the order
  // the random draws placed it. A batch keeps its layering while it falls and settles and each batch lands on
  // the previous one, so the particle arrays stay roughly sorted by height: a particle's neighbours are
  // near it in memory, and the contact loop's reads of their state hit the caches (what it buys:
  // bench/BENCHMARKS.md, "Figures moved from code comments"). The draws, and so the placed spheres, are the
  // same in either order.
  struct CellOf {
    int iz, iy, ix;
  };
  std::vector<CellOf> cell_of(placed.size());
  for (std::size_t q = 0; q < placed.size(); ++q) cell_index(placed[q], cell_of[q].ix, cell_of[q].iy, cell_of[q].iz);
  std::vector<std::size_t> order(placed.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const CellOf& ca = cell_of[a];
    const CellOf& cb = cell_of[b];
    if (ca.iz != cb.iz) return ca.iz < cb.iz;
    if (ca.iy != cb.iy) return ca.iy < cb.iy;
    if (ca.ix != cb.ix) return ca.ix < cb.ix;
    return a < b;  // a total order: the same scene and seed always give the same arrays
  });
  for (std::size_t q : order)
    system.add_particle(placed[q], scene.feeding.initial_velocity_m_s, Vec3::Zero(), radii[q], scene.particle_density_kg_m3);
}

}  // namespace dem
