// Bitwise digest of a few short simulations, for checking that an optimisation leaves the trajectory
// unchanged: build it before and after the change and compare the printed hashes (they must match exactly).
// Covers every normal/tangential/rolling sub-model and every boundary set, with rebuilds and moving contacts.
// Usage: bench_digest [steps [chunk]]   (default 400 steps, one step() at a time; with a chunk, System::advance
// of that many steps at a time, which must print the same digests). Not a test: the reference is whatever the
// previous build printed.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <stdexcept>
#include <string>

#include <gsl/gsl_rng.h>

#include "step/system.hpp"

namespace {

using namespace dem;

struct Digest {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) h = (h ^ c[k]) * 1099511628211ULL;
  }
  void vec(const Vec3& v) { bytes(v.data(), 3 * sizeof(double)); }
  void num(double x) { bytes(&x, sizeof x); }
};

std::uint64_t digest(const System& sys) {
  Digest d;
  const Particles& p = sys.particles();
  for (std::size_t i = 0; i < p.size(); ++i) {
    d.vec(p.position[i]);
    d.vec(p.velocity[i]);
    d.vec(p.angular_velocity[i]);
    d.vec(p.force[i]);
    d.vec(p.torque[i]);
  }
  const NeighborList& nl = sys.neighbors();
  const PairForces& pf = sys.pair_forces();
  for (std::size_t k = 0; k < nl.pair_count(); ++k) {
    d.vec(nl.history.vec(k, 0));
    if (!pf.in_contact[k]) continue;  // only contacts carry meaningful per-pair results
    d.vec(pf.force_on_i[k]);
    d.vec(pf.tangential_on_i[k]);
    d.vec(pf.torque_on_j[k]);
    d.num(pf.normal_N[k]);
    d.bytes(&pf.sliding[k], 1);
  }
  const WallContacts& wc = sys.wall_contacts();
  for (int w = 0; w < WallContacts::Count; ++w)
    for (std::size_t i = 0; i < wc.force[w].size(); ++i) {
      d.vec(wc.force[w][i]);
      d.vec(wc.history[w].vec(i, 0));
      d.num(wc.normal_N[w][i]);
    }
  return d.h;
}

// A jittered lattice with random velocities and spins, so that contacts open, close, slide and the list rebuilds.
System make_scene(const std::string& normal, const std::string& tangential, const std::string& rolling, int walls,
                  int side) {
  SystemSettings s;
  s.dt_s = 1e-6;
  s.skin_m = 1e-4;
  s.contact.normal = normal;
  s.contact.tangential = tangential;
  s.contact.rolling = rolling;
  s.contact.tangential_damping_ratio = 0.3;
  s.particle_material.rolling_friction_m = 1e-5;
  s.wall_material.rolling_friction_m = 1e-5;
  const double d = 2e-3, spacing = 1.0 * d;
  if (walls == 0) {
    s.gravity_m_s2 = Vec3::Zero();
    s.container.side = SideWall::Periodic;
    s.container.set_period(Vec3(side * spacing, side * spacing, side * spacing));
  } else if (walls == 1) {
    s.container.side = SideWall::Cylinder;
    s.container.cylinder_radius_m = std::sqrt(2.0) * 0.5 * (side - 1) * spacing + 0.5 * d - 2e-5;  // corners touch
    s.container.floor = true;
    s.container.floor_height_m = -0.5 * (side - 1) * spacing - 0.5 * d + 2e-5;  // bottom layer touches
  } else {
    s.container.floor = true;
    s.container.floor_height_m = -0.5 * (side - 1) * spacing - 0.5 * d + 2e-5;
  }
  System sys(s);
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 7);
  auto u = [&] { return gsl_rng_uniform(rng) - 0.5; };
  for (int z = 0; z < side; ++z)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const Vec3 pos = (Vec3(x, y, z) - Vec3::Constant(0.5 * (side - 1))) * spacing + 4e-5 * Vec3(u(), u(), u());
        sys.add_particle(pos, 0.3 * Vec3(u(), u(), u()), 300 * Vec3(u(), u(), u()), 0.5 * d * (1 + 0.1 * u()), 2500);
      }
  gsl_rng_free(rng);
  sys.prepare();
  return sys;
}

// A count argument: a whole number from 0 on, or an error naming it (std::stoi threw "stoi" and terminated).
int count_argument(const char* name, const char* text) {
  const std::string s = text;
  std::size_t used = 0;
  int value = -1;
  try {
    value = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || value < 0)
    throw std::invalid_argument(std::string(name) + " = '" + s + "': expected a whole number from 0 on");
  return value;
}

int run(int argc, char** argv) {
  const int steps = argc > 1 ? count_argument("steps", argv[1]) : 400;
  const int chunk = argc > 2 ? count_argument("chunk", argv[2]) : 0;
  const std::string normals[] = {"viscoelastic", "restitution"};
  const std::string tangentials[] = {"mindlin_deresiewicz", "linear_spring"};
  const std::string rollings[] = {"none", "own_omega", "relative_omega"};
  std::uint64_t all = 0;
  for (int walls = 0; walls < 3; ++walls)
    for (auto nm : normals)
      for (auto tm : tangentials)
        for (auto rm : rollings) {
          System sys = make_scene(nm, tm, rm, walls, 8);
          if (chunk > 0)
            for (int k = 0; k < steps; k += chunk) sys.advance(static_cast<std::uint64_t>(std::min(chunk, steps - k)));
          else
            for (int k = 0; k < steps; ++k) sys.step();
          const std::uint64_t h = digest(sys);
          all = all * 31 + h;
          std::printf("%-60s builds %4zu  %016llx  E_kin %.17g J\n", sys.force_model_name().c_str(),
                      sys.neighbors().builds(), static_cast<unsigned long long>(h), sys.kinetic_energy_J());
        }
  std::printf("all %016llx\n", static_cast<unsigned long long>(all));
  return 0;
}

}  // namespace

// A bad DEM_SIMD (read at the first force evaluation) or argument is an exception: reported, exit 1, as dem
// does (it terminated the program with a core dump).
int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_digest: %s\n", e.what());
    return 1;
  }
}
