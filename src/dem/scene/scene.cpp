#include "scene/scene.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

#include "boundary/walls.hpp"
#include "law/registry.hpp"
#include "law/scales.hpp"

namespace dem {

namespace {

std::string fmt(double v);

// `rolling` is contact.rolling.model. With `none` the rolling-resistance length is no parameter of the law: a
// rolling_friction given with it was read and ignored (a sweep of mu_r under model none ran one scene several
// times), and the run file recorded the default 3e-6 m for runs that had no rolling resistance. Under `none` the
// key defaults to 0, the value the run has, and any other value is refused.
Material read_material(MapReader m, const Material& fallback, const std::string& rolling) {
  Material mat;
  mat.youngs_modulus_Pa = m.number("youngs_modulus", fallback.youngs_modulus_Pa, positive(), "Pa");
  mat.poisson_ratio = m.number("poisson_ratio", fallback.poisson_ratio, in_open_interval(-1, 0.5), "1");
  mat.sliding_friction = m.number("sliding_friction", fallback.sliding_friction, non_negative(), "1");
  const bool rolling_off = rolling == "none";
  mat.rolling_friction_m =
      m.number("rolling_friction", rolling_off ? 0.0 : fallback.rolling_friction_m, non_negative(), "m");
  if (rolling_off && mat.rolling_friction_m != 0)
    m.fail("rolling_friction", m.value_text("rolling_friction", "m"),
           "0 with contact.rolling.model none, which has no rolling resistance and would ignore it (set "
           "contact.rolling.model: own_omega or relative_omega to use it, or rolling_friction: 0)");
  m.finish();
  return mat;
}

// contact.rolling.model, read ahead of the materials (whose rolling_friction depends on it) by a reader of its
// own; read_contact reads and checks the contact map in full.
std::string rolling_model(MapReader root) {
  MapReader rolling = root.map("contact").map("rolling");
  return rolling.choice("model", ContactModelSettings{}.rolling, rolling_law_names());
}

// The materials are read first: the tangential keys only matter where a contact has sliding friction.
void read_contact(MapReader c, ContactModelSettings& s, const Material& particles, const Material& walls) {
  {
    MapReader n = c.map("normal");
    s.normal = n.choice("model", s.normal, normal_law_names());
    s.dissipation_time_s = n.number("dissipation_time", s.dissipation_time_s, non_negative(), "s");
    s.damping_prefactor = n.number("damping_prefactor", s.damping_prefactor, positive(), "1");
    s.restitution = n.number("restitution", s.restitution, in_half_open(0, 1), "1");
    // Each of these keys sets one normal law's parameter (docs/scene.md). Given another value than its default
    // with the other law, it was read and ignored: `restitution: 0.1` on the study's viscoelastic scene ran the
    // viscoelastic law unchanged. Refused instead. The default itself is accepted: the resolved scene
    // (scene_yaml) lists every key, the other law's at its default, and must read back.
    const ContactModelSettings defaults;
    const struct {
      const char* key;
      const char* law;
      double value, fallback;
    } own[] = {{"dissipation_time", "viscoelastic", s.dissipation_time_s, defaults.dissipation_time_s},
               {"damping_prefactor", "viscoelastic", s.damping_prefactor, defaults.damping_prefactor},
               {"restitution", "restitution", s.restitution, defaults.restitution}};
    const bool known_law = s.normal == "viscoelastic" || s.normal == "restitution";
    for (const auto& k : own) {
      if (known_law && s.normal != k.law && k.value != k.fallback)
        n.fail(k.key, k.key == std::string("dissipation_time") ? n.value_text(k.key, "s") : n.value_text(k.key),
               std::string("no ") + k.key + " other than its default " + fmt(k.fallback) + " with contact.normal.model " +
                   s.normal + ": it is a parameter of the " + k.law + " law only, and " + s.normal +
                   " would ignore it (set contact.normal.model: " + k.law + " to use it)");
    }
    // p multiplies A (f = k_H(delta^{3/2} + p A sqrt(delta) delta_dot)): with A = 0 the law is elastic and any p
    // gives the same run. The default is accepted, as above.
    if (s.normal == "viscoelastic" && s.dissipation_time_s == 0 && s.damping_prefactor != defaults.damping_prefactor)
      n.fail("damping_prefactor", n.value_text("damping_prefactor"),
             "no damping_prefactor other than its default " + fmt(defaults.damping_prefactor) +
                 " with contact.normal.dissipation_time 0: the prefactor p multiplies the dissipation time A, so an "
                 "elastic contact (A = 0) would ignore it (set a dissipation_time > 0 to use it)");
    n.finish();
  }
  {
    MapReader t = c.map("tangential");
    s.tangential = t.choice("model", s.tangential, tangential_law_names());
    s.tangential_damping_ratio = t.number("damping_ratio", s.tangential_damping_ratio, non_negative(), "1");
    s.lever_arm = t.choice("lever_arm", s.lever_arm, {kLeverArmRadius, kLeverArmHalfOverlap});
    // sliding_friction 0 switches the tangential force off (law/contact_law.hpp selects 0 for a frictionless
    // kind of contact, and the stability limit has no tangential mode then). With both materials frictionless
    // no contact has one, and the damping ratio and the lever arm (which enters only the tangential slip and
    // the torque of the tangential force) would be ignored.
    if (particles.sliding_friction == 0 && walls.sliding_friction == 0) {
      const std::string frictionless =
          " with particles.material.sliding_friction and walls.material.sliding_friction both 0: no contact has a "
          "tangential force, and the tangential law would ignore it (give a material a sliding_friction > 0 to use it)";
      if (s.tangential_damping_ratio != 0)
        t.fail("damping_ratio", t.value_text("damping_ratio"), "a damping_ratio of 0" + frictionless);
      if (s.lever_arm != kLeverArmRadius)
        t.fail("lever_arm", t.value_text("lever_arm"), std::string("lever_arm ") + kLeverArmRadius + " (its default)" + frictionless);
    }
    t.finish();
  }
  {
    MapReader r = c.map("rolling");
    s.rolling = r.choice("model", s.rolling, rolling_law_names());
    r.finish();
  }
  c.finish();
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

void read_settle(MapReader m, SettleSettings& s) {
  s.kinetic_energy_per_mgd = m.number("kinetic_energy", s.kinetic_energy_per_mgd, positive(), "m g d per particle");
  s.force_tolerance = m.number("force_tolerance", s.force_tolerance, positive(), "1");
  s.window_s = m.number("window", s.window_s, positive(), "s");
  s.min_time_s = m.number("min_time", s.min_time_s, non_negative(), "s");
  s.max_time_s = m.number("max_time", s.max_time_s, positive(), "s");
  s.check_interval_s = m.number("check_interval", s.check_interval_s, positive(), "s");
  // The two keys conflict: either may be the one to change (a --set of one meets the other's default).
  if (s.max_time_s < s.min_time_s)
    m.fail("max_time", fmt(s.max_time_s) + " s", "a time >= " + m.key_path("min_time") + " = " + fmt(s.min_time_s) +
                           " s (" + m.key_path("min_time") + " and " + m.key_path("max_time") +
                           " conflict: raise max_time or lower min_time)");
  m.finish();
}


// parse_scene, one function per section of the scene file (docs/scene.md), in the order they are read, then
// the checks that need several sections.

void read_time(MapReader t, Scene& s) {
  s.system.dt_s = t.number("step", s.system.dt_s, positive(), "s");
  s.duration_s = t.number("duration", 0.0, non_negative(), "s");
  s.allow_unstable_dt = t.boolean("allow_unstable", false);
  t.finish();
}

void read_particles(MapReader p, Scene& s, const std::string& rolling) {
  s.particle_density_kg_m3 = p.number("density", s.particle_density_kg_m3, positive(), "kg/m^3");
  s.particle_diameter_m = p.number("diameter", s.particle_diameter_m, positive(), "m");
  s.diameter_spread = p.number("diameter_spread", 0.0, in_interval(0, 0.9), "1");
  s.system.particle_material = read_material(p.map("material"), Material{}, rolling);
  p.list_of_maps("list", [&](MapReader& e, std::size_t) {
    ExplicitParticle q;
    q.position_m = e.vec3("position", Vec3::Zero(), "m");
    if (!e.has("position")) e.fail("position", "(nothing)", "a list of 3 numbers (m); the key is required");
    q.velocity_m_s = e.vec3("velocity", Vec3::Zero(), "m/s");
    q.angular_velocity_rad_s = e.vec3("angular_velocity", Vec3::Zero(), "rad/s");
    q.radius_m = e.number("radius", 0.5 * s.particle_diameter_m, positive(), "m");
    s.particles.push_back(q);
  });
  p.finish();
}

// Read after the container: the walls are the floor and the cylinder (boundary/walls.hpp; periodic sides are
// no walls). Without either no particle ever touches a wall, and walls.material was read and ignored by the run:
// it entered only what is computed for a wall that is not there (the particle-wall mode of the stability limit, a
// stiffer wall refusing a step, the energy check's bound, the run file's wall attributes). Each of its keys is
// refused there at another value than its default, the particle material's (the resolved scene lists it).
void read_walls(MapReader w, Scene& s, const std::string& rolling) {
  MapReader m = w.map("material");
  s.system.wall_material = read_material(m, s.system.particle_material, rolling);
  const Container& box = s.system.container;
  if (!box.floor && !box.cylinder()) {
    const Material& wall = s.system.wall_material;
    const Material& particle = s.system.particle_material;
    const struct {
      const char* key;
      double value, fallback;
      const char* unit;
    } keys[] = {{"youngs_modulus", wall.youngs_modulus_Pa, particle.youngs_modulus_Pa, "Pa"},
                {"poisson_ratio", wall.poisson_ratio, particle.poisson_ratio, ""},
                {"sliding_friction", wall.sliding_friction, particle.sliding_friction, ""},
                {"rolling_friction", wall.rolling_friction_m, particle.rolling_friction_m, "m"}};
    const std::string side = box.periodic() ? "periodic (periodic sides are no walls)" : "none";
    for (const auto& k : keys)
      if (k.value != k.fallback)
        m.fail(k.key, m.value_text(k.key, k.unit),
               "the particle material's " + fmt(k.fallback) + (*k.unit ? std::string(" ") + k.unit : "") +
                   " (its default) in a scene without walls (container.floor is false and container.side is " + side +
                   "): no particle touches a wall, so the run would ignore the wall material (give the container a "
                   "floor or a cylinder to use it, or leave walls.material out)");
  }
  w.finish();
}

void read_neighbor(MapReader n, Scene& s) {
  s.system.skin_m = n.number("skin", 0.2 * s.particle_diameter_m, positive(), "m");
  n.finish();
}

void read_container(MapReader c, Scene& s, double max_radius) {
  Container& box = s.system.container;
  box.floor = c.boolean("floor", true);
  box.floor_height_m = 0;
  const std::string side = c.choice("side", "none", {"none", "cylinder", "periodic"});
  if (side == "cylinder") {
    box.side = SideWall::Cylinder;
    const double d = c.required_number("diameter", positive(), "m");
    if (d <= 2 * max_radius)
      c.fail("diameter", fmt(d) + " m", "a diameter larger than the largest particle (" + fmt(2 * max_radius) + " m)");
    box.cylinder_radius_m = 0.5 * d;
  } else if (c.has("diameter")) {
    // Refused for what it is, whatever its value ("diameter: abc" with a periodic side was told to be a number).
    c.fail("diameter", c.value_text("diameter", "m"), "no diameter unless container.side is cylinder (it is " + side + ")");
  }
  if (side == "periodic") {
    box.side = SideWall::Periodic;
    const std::vector<double> sides = c.numbers("box", positive(), "m");
    if (sides.size() != 2) c.fail("box", std::to_string(sides.size()) + " values", "two box sides [lx, ly] (m)");
    const double period_z = c.number("period_z", 0.0, non_negative(), "m");
    const double need = 2 * (2 * max_radius + s.system.skin_m);
    // Minimum image is only unambiguous when a box side exceeds twice the interaction reach.
    for (int a = 0; a < 2; ++a)
      if (sides[a] <= need)
        c.fail("box[" + std::to_string(a) + "]", fmt(sides[a]) + " m",
               "a side larger than 2 (d_max + skin) = " + fmt(need) + " m");
    if (period_z > 0 && period_z <= need)
      c.fail("period_z", fmt(period_z) + " m", "0 (not periodic) or a length larger than " + fmt(need) + " m");
    if (period_z > 0 && box.floor)
      c.fail("period_z", fmt(period_z) + " m", "0 when container.floor is true (a floor cannot be periodic in z)");
    box.set_period(Vec3(sides[0], sides[1], period_z));
  } else if (c.has("box") || c.has("period_z")) {
    const std::string key = c.has("box") ? "box" : "period_z";
    c.fail(key, c.value_text(key, "m"), "no " + key + " unless container.side is periodic (it is " + side + ")");
  }
  c.finish();
}

void read_check(MapReader ch, Scene& s) {
  s.impact_speed_m_s = ch.number("impact_speed", s.impact_speed_m_s, positive(), "m/s");
  ch.finish();
}

void read_feeding(MapReader f, Scene& s) {
  FeedingSettings& fd = s.feeding;
  fd.enabled = f.has("particles") || f.has("fill_height");
  if (f.has("particles") && f.has("fill_height"))
    f.fail("fill_height", f.value_text("fill_height", "m"),
           "either feeding.particles or feeding.fill_height, not both (feeding.particles is " + f.value_text("particles") + ")");
  if (f.has("batches") && f.has("batch_size"))
    f.fail("batch_size", f.value_text("batch_size"),
           "either feeding.batches or feeding.batch_size, not both (feeding.batches is " + f.value_text("batches") + ")");
  fd.total_particles = f.integer("particles", 0, 1, 10'000'000);
  fd.fill_height_m = f.number("fill_height", 0.0, positive(), "m");
  fd.batch_size = f.integer("batch_size", 0, 1, 10'000'000);
  if (fd.by_fill_height()) {
    if (fd.batch_size == 0)
      f.fail("fill_height", fmt(fd.fill_height_m) + " m", "a feeding.batch_size to go with it (batches of that size are fed until the free surface reaches the height)");
    if (f.has("batches"))
      f.fail("batches", f.value_text("batches"), "no feeding.batches with feeding.fill_height (batches of feeding.batch_size are fed until the height is reached; bound them with feeding.max_batches)");
    fd.batches = f.integer("max_batches", 1000, 1, 100'000);
  } else {
    if (f.has("max_batches"))
      f.fail("max_batches", f.value_text("max_batches"), "feeding.max_batches only with feeding.fill_height");
    if (fd.batch_size > 0) {
      fd.batches = (fd.total_particles + fd.batch_size - 1) / fd.batch_size;
    } else {
      fd.batches = f.integer("batches", 1, 1, 100'000);
      if (fd.enabled && fd.batches > fd.total_particles)
        f.fail("batches", std::to_string(fd.batches), "at most feeding.particles (" + std::to_string(fd.total_particles) + ")");
    }
  }
  fd.insertion_gap_m = f.number("insertion_gap", 2 * s.particle_diameter_m, non_negative(), "m");
  fd.packing_of_insertion = f.number("insertion_packing", fd.packing_of_insertion, in_half_open(0, 0.5), "1");
  // The largest batch's insertion region, in cells of one largest diameter (insertion.cpp: its grid indexes
  // cells with int): a packing so small that the region is 2^30 cells tall (2e6 km for 2 mm spheres) is a slip,
  // and the cell index would overflow (undefined behaviour) as the region grows. Refused before any simulation.
  const double cross_section = s.system.container.cross_section_m2();
  if (fd.enabled && cross_section > 0 && fd.batches > 0) {
    const std::size_t largest = fd.batch_size > 0 ? fd.batch_size : (fd.total_particles + fd.batches - 1) / fd.batches;
    const double d = s.particle_diameter_m, spread = s.diameter_spread;
    const double region_m = static_cast<double>(largest) * M_PI / 6.0 * d * d * d * (1 + spread * spread) /
                            (cross_section * fd.packing_of_insertion);
    const double cells = region_m / (d * (1 + spread));
    if (cells >= 0x1p30)
      f.fail("insertion_packing", f.value_text("insertion_packing"),
             "a packing that keeps a batch's insertion region below 2^30 particle diameters tall (at this value a batch of " +
                 std::to_string(largest) + " needs " + fmt(region_m) + " m)");
  }
  fd.initial_velocity_m_s = f.vec3("initial_velocity", Vec3::Zero(), "m/s");
  read_settle(f.map("settle"), fd.settle);
  // A feeding map without its amount (feeding.particles or feeding.fill_height, say deleted or misspelt and
  // set to null) made the scene a plain run: `dem run` finished with 0 particles in 0 steps and exit 0, every
  // other feeding key unused. Refused, naming the first key that was given for nothing. An empty or null map
  // is still no feeding (docs/scene.md: an absent map is an empty one).
  if (!fd.enabled) {
    for (const char* key : {"batches", "batch_size", "max_batches", "insertion_gap", "insertion_packing",
                            "initial_velocity", "settle"}) {
      if (f.has(key))
        f.fail(key, f.value_text(key),
               "feeding.particles or feeding.fill_height beside it: a scene feeds only with one of them, and "
               "without either it is a plain run of time.duration in which every feeding key is unused");
    }
  }
  const std::string what = fd.by_fill_height() ? "fill_height" : "particles";
  const std::string amount = fd.by_fill_height() ? fmt(fd.fill_height_m) + " m" : std::to_string(fd.total_particles);
  if (fd.enabled && s.system.container.side == SideWall::None)
    f.fail(what, amount, "a container with a side wall (cylinder or periodic) to feed into");
  if (fd.enabled && !s.system.container.floor)
    f.fail(what, amount, "a container with a floor (container.floor: true)");
  // The batches fall onto the floor and are settled when the floor and wall carry their weight, -m g_z, with
  // a kinetic energy in units of m |g| d: without a downward gravity no batch could ever settle (each would
  // run to feeding.settle.max_time, up to feeding.max_batches of them), and with g = 0 the criterion divides
  // by 0.
  if (fd.enabled && !(s.system.gravity_m_s2.z() < 0)) {
    const Vec3& g = s.system.gravity_m_s2;
    throw SceneError("scene key 'gravity': got [" + fmt(g.x()) + ", " + fmt(g.y()) + ", " + fmt(g.z()) +
                     "] m/s^2, expected a downward z component (< 0 m/s^2) when feeding (feeding." + what + " is " + amount +
                     "): the batches settle onto the floor under gravity");
  }
  f.finish();
}

void read_measure(MapReader m, Scene& s) {
  s.measure.slab_height_m = m.number("slab_height", 3 * s.particle_diameter_m, positive(), "m");
  const double thinnest = kMinSlabHeightOverDiameter * s.particle_diameter_m;
  if (s.measure.slab_height_m < thinnest)
    m.fail("slab_height", fmt(s.measure.slab_height_m) + " m",
           "a height >= particles.diameter / 100 = " + fmt(thinnest) + " m (the paper's slabs are 3 d = " +
               fmt(3 * s.particle_diameter_m) + " m)");
  m.finish();
}

void read_output(MapReader o, Scene& s) {
  s.output.sample_interval_s = o.number("sample_interval", 0.0, non_negative(), "s");
  s.output.sample_times_s = o.numbers("sample_times", non_negative(), "s");
  o.finish();
}

// A feeding run lasts until its last batch is recorded and writes no snapshots: time.duration and the output
// keys are the plain run's (docs/scene.md) and were read and ignored in a feeding scene. Refused at any value
// but their defaults (0 and [], which the resolved scene lists).
void check_plain_run_keys(const Scene& s) {
  if (!s.feeding.enabled) return;
  const std::string why = " in a feeding scene (feeding." + std::string(s.feeding.by_fill_height() ? "fill_height" : "particles") +
                          " is given): a feeding run lasts until its last batch is recorded and writes no snapshots, so it "
                          "would ignore it (the key is for plain runs)";
  auto fail = [&](const std::string& key, const std::string& value, const std::string& expected) {
    throw SceneError("scene key '" + key + "': got " + value + ", expected " + expected + why);
  };
  if (s.duration_s != 0) fail("time.duration", fmt(s.duration_s) + " s", "0");
  if (s.output.sample_interval_s != 0) fail("output.sample_interval", fmt(s.output.sample_interval_s) + " s", "0");
  if (!s.output.sample_times_s.empty()) {
    std::string times = "[";
    for (std::size_t i = 0; i < s.output.sample_times_s.size(); ++i)
      times += (i > 0 ? ", " : "") + fmt(s.output.sample_times_s[i]);
    fail("output.sample_times", times + "] s", "[] (no times)");
  }
}

// The converse: two keys only the feeding reads. The seed draws the fed particles (their diameters and positions,
// protocol/feeding.cpp; nothing else reads it), and particles.diameter_spread is the spread of their diameters
// (listed particles take their own radius). A plain run feeds none, and read both and ignored them: repeats of a
// plain run under distinct seeds were one run several times, and a spread only lowered the stability limit and
// widened the container's checks for spheres the run never has. Refused at any value but their defaults (1 and 0,
// which the resolved scene lists).
void check_feeding_keys_of_a_plain_run(const Scene& s) {
  if (s.feeding.enabled) return;
  const std::string plain = " in a plain run (no feeding.particles or feeding.fill_height: its particles are "
                            "particles.list, and no particle is fed)";
  if (s.seed != 1)
    throw SceneError("scene key 'seed': got " + std::to_string(s.seed) + ", expected 1 (its default)" + plain +
                     ": the seed draws only the fed particles' diameters and positions, so the run would ignore it "
                     "(runs under distinct seeds would be the same run)");
  if (s.diameter_spread != 0)
    throw SceneError("scene key 'particles.diameter_spread': got " + fmt(s.diameter_spread) + ", expected 0 (its default)" +
                     plain + ": the spread is that of the fed particles' diameters, so the run would ignore it (it "
                     "would only lower the stability limit and widen the container's checks for spheres the run "
                     "never has; listed particles take their own radius)");
}

// Explicit particles must lie inside the container and must not overlap a wall or each other by more than
// kMaxInitialOverlap of the (smaller) radius: a static contact starts at ~0.03% of d (docs/physics.md §3), so
// that allows any resting start, while a larger initial overlap would launch the particles (and
// System::max_overlap_fraction, 25%, would stop the run). Such scenes are rejected, not resolved.
void check_explicit_particles(const Scene& s) {
  constexpr double kMaxInitialOverlap = 0.05;
  const Container& box = s.system.container;
  auto position_text = [](const Vec3& x) {
    std::ostringstream pos;
    pos << "[" << x.x() << ", " << x.y() << ", " << x.z() << "] m";
    return pos.str();
  };
  for (std::size_t k = 0; k < s.particles.size(); ++k) {
    const auto& q = s.particles[k];
    const std::string key = "particles.list[" + std::to_string(k) + "].position";
    const std::string pos = position_text(q.position_m);
    // The walls' geometry as the engine takes it (boundary/walls.hpp).
    if (box.floor && FloorWall::of(box).overlap(q.position_m, q.radius_m) > kMaxInitialOverlap * q.radius_m)
      throw SceneError("scene key '" + key + "': got " + pos + ", expected a centre at least " +
                       fmt(1 - kMaxInitialOverlap) + " radius above the floor at z = 0 (an initial overlap of at most " +
                       fmt(100 * kMaxInitialOverlap) + "% of the radius)");
    if (box.cylinder() && CylinderWall::of(box).overlap(q.position_m, q.radius_m) > kMaxInitialOverlap * q.radius_m)
      throw SceneError("scene key '" + key + "': got " + pos + ", expected a centre inside the cylinder (radius " +
                       fmt(box.cylinder_radius_m) + " m) by at least " + fmt(1 - kMaxInitialOverlap) +
                       " radius (an initial wall overlap of at most " + fmt(100 * kMaxInitialOverlap) + "% of the radius)");
    // A periodic box spans [-L/2, L/2) in each periodic direction; a listed position outside it is an error,
    // not wrapped into the box silently.
    for (int a = 0; a < 3; ++a) {
      const double length = box.period_m[a];
      if (!(length > 0)) continue;
      const double x = q.position_m[a];
      if (!(x >= -0.5 * length && x < 0.5 * length)) {
        static const char* const kAxis[] = {"x", "y", "z"};
        throw SceneError("scene key '" + key + "': got " + pos + ", expected " + kAxis[a] + " = " + fmt(x) +
                         " m inside the periodic box, [" + fmt(-0.5 * length) + ", " + fmt(0.5 * length) +
                         ") m (" + (a < 2 ? "container.box" : "container.period_z") +
                         "); listed particles must lie inside the container");
      }
    }
  }
  // Pairs: O(n^2) over the explicit list (a few hundred particles at most; a scene's list is stored whole
  // in the run file).
  for (std::size_t a = 0; a < s.particles.size(); ++a)
    for (std::size_t b = a + 1; b < s.particles.size(); ++b) {
      const auto& p = s.particles[a];
      const auto& q = s.particles[b];
      const double overlap = p.radius_m + q.radius_m - box.minimum_image(q.position_m - p.position_m).norm();
      const double fraction = overlap / std::min(p.radius_m, q.radius_m);
      if (fraction > kMaxInitialOverlap)
        throw SceneError("scene key 'particles.list[" + std::to_string(b) + "].position': got " +
                         position_text(q.position_m) + ", which overlaps particles.list[" + std::to_string(a) +
                         "] by " + fmt(100 * fraction) + "% of the smaller radius; expected at most " +
                         fmt(100 * kMaxInitialOverlap) + "% (overlapping particles are rejected, not resolved)");
    }
}

// The derived scales must be finite numbers > 0: inputs that are each in range can still overflow or
// underflow in them (particles.diameter = 1e-200 m gives a sphere mass of 0 kg and a stability limit of nan,
// which no time step is below). Refused even with time.allow_unstable: such a scene has no scales to run at.
void check_derived_scales(const Scene& s, const DerivedScales& sc) {
  const std::pair<const char*, double> scales[] = {
      {"stability limit of time.step (s)", sc.critical_dt_s},
      {"Rayleigh time (s)", sc.rayleigh_time_s},
      {"particle-particle effective mass (kg)", sc.particle_particle.mass_eff_kg},
      {"particle-particle Hertz constant (N/m^1.5)", sc.particle_particle.hertz_constant},
      {"particle-particle collision time (s)", sc.particle_particle.collision_time_s},
      {"particle-particle maximum overlap (m)", sc.particle_particle.max_overlap_m},
      {"particle-wall effective mass (kg)", sc.particle_wall.mass_eff_kg},
      {"particle-wall Hertz constant (N/m^1.5)", sc.particle_wall.hertz_constant},
      {"particle-wall collision time (s)", sc.particle_wall.collision_time_s},
      {"particle-wall maximum overlap (m)", sc.particle_wall.max_overlap_m},
  };
  std::string bad;
  for (const auto& [name, value] : scales)
    if (!(std::isfinite(value) && value > 0)) bad += (bad.empty() ? "" : ", ") + std::string(name) + " = " + fmt(value);
  if (!std::isfinite(sc.static_floor_overlap_m))
    bad += (bad.empty() ? "" : ", ") + std::string("static floor overlap (m) = ") + fmt(sc.static_floor_overlap_m);
  if (bad.empty()) return;
  const Material& p = s.system.particle_material;
  const Material& w = s.system.wall_material;
  throw SceneError(
      "scene keys 'particles.diameter' = " + fmt(s.particle_diameter_m) + " m (smallest radius " +
      fmt(2 * sc.particle_particle.radius_eff_m) + " m, with particles.diameter_spread = " + fmt(s.diameter_spread) +
      " and the particles.list radii), 'particles.density' = " + fmt(s.particle_density_kg_m3) +
      " kg/m^3, 'particles.material.youngs_modulus' = " + fmt(p.youngs_modulus_Pa) +
      " Pa, 'particles.material.poisson_ratio' = " + fmt(p.poisson_ratio) + ", 'walls.material.youngs_modulus' = " +
      fmt(w.youngs_modulus_Pa) + " Pa, 'walls.material.poisson_ratio' = " + fmt(w.poisson_ratio) +
      ", 'check.impact_speed' = " + fmt(s.impact_speed_m_s) + " m/s and 'gravity' = [" +
      fmt(s.system.gravity_m_s2.x()) + ", " + fmt(s.system.gravity_m_s2.y()) + ", " + fmt(s.system.gravity_m_s2.z()) +
      "] m/s^2 give derived scales that are not " +
      "finite numbers > 0: " + bad + "; expected inputs whose derived scales (docs/physics.md §3) are finite");
}

// Which contact and mode set the stability limit, with the damping ratios that lower it and the limit in Rayleigh
// times (0.689 for the paper's material): a step refused after a change of the damping (contact.normal.
// dissipation_time = 1e-2 s gave a limit of 0.006 T_R) said only that the step was too large.
std::string limiting_mode_text(const Scene& s, const DerivedScales& sc) {
  const bool wall = sc.particle_wall.critical_dt_s < sc.particle_particle.critical_dt_s;
  const ContactScales& c = wall ? sc.particle_wall : sc.particle_particle;
  const bool friction = (wall ? s.system.wall_material : s.system.particle_material).sliding_friction > 0;
  return std::string("the limit is ") + fmt(sc.critical_dt_s / sc.rayleigh_time_s) + " Rayleigh times, set by the " +
         (wall ? "particle-wall" : "particle-particle") + " contact's " +
         (c.tangential_mode_limits ? "sticking tangential" : "normal") + " mode (damping ratio of the normal mode " +
         fmt(c.normal_damping_ratio) +
         (friction ? ", of the tangential mode " + fmt(c.tangential_damping_ratio) : std::string()) + ")";
}

// The smallest diameter the limit is taken at, and where it comes from: particles.diameter_spread (d (1 - spread))
// or a listed particle's radius. A spread of 0.9 gave a limit ten times lower, and the message named only
// time.step and a diameter of 0.0002 m.
std::string smallest_diameter_text(const Scene& s, const DerivedScales& sc) {
  const double smallest = 4 * sc.particle_particle.radius_eff_m;
  std::string t = "diameter " + fmt(smallest) + " m";
  const double fed = s.particle_diameter_m * (1 - s.diameter_spread);
  if (s.diameter_spread > 0 && smallest == fed)
    t += " = particles.diameter " + fmt(s.particle_diameter_m) + " m x (1 - particles.diameter_spread " +
         fmt(s.diameter_spread) + "), the stability limit falling with it";
  else if (smallest < s.particle_diameter_m)
    t += ", twice the smallest particles.list radius";
  return t;
}

// Time step: refuse one that cannot be stable for the stiffest expected contact, unless forced. Written as
// !(dt < limit) so that a limit that is not a number refuses every step (derived scales that are not finite
// are refused before).
void check_time_step(const Scene& s) {
  const DerivedScales sc = derived_scales(s);
  check_derived_scales(s, sc);
  if (!(s.system.dt_s < sc.critical_dt_s) && !s.allow_unstable_dt) {
    const double study_dt = kStudyStepOverRayleighTime * sc.rayleigh_time_s;
    throw SceneError("scene key 'time.step': got " + fmt(s.system.dt_s) + " s, expected a step below the stability limit " +
                     fmt(sc.critical_dt_s) + " s (2/(omega (sqrt(1 + zeta^2) + zeta)) of the contact modes, normal and " +
                     "sticking tangential (on m*/3.5: the slip also turns the spheres), with their stiffness and " +
                     "damping ratio zeta at " +
                     "check.impact_speed = " + fmt(s.impact_speed_m_s) + " m/s; " + limiting_mode_text(s, sc) +
                     "; Rayleigh time " + fmt(sc.rayleigh_time_s) + " s of the smallest spheres, " +
                     smallest_diameter_text(s, sc) + "; the study's scenes step " +
                     fmt(kStudyStepOverRayleighTime) + " Rayleigh times, " + fmt(study_dt) + " s here" +
                     (study_dt < sc.critical_dt_s
                          ? std::string()
                          : ", which is not below the limit either: a limit under that fraction comes from the damping "
                            "ratios (contact.normal.dissipation_time or restitution, contact.tangential.damping_ratio) "
                            "or a fast check.impact_speed, not from the step") +
                     "); set time.allow_unstable: true to run anyway");
  }
}
}  // namespace

Scene parse_scene(const YAML::Node& root_node) {
  Scene s;
  MapReader root(root_node, "");
  // The feeding's generator (GSL's MT19937, protocol/insertion.cpp) uses only the low 32 bits of its seed and
  // takes 0 for its default 4357: seed 0 drew the numbers of 4357, and 2^32 + 1 those of 1, so repeats
  // listed with distinct seeds could be the same run. Each seed of 1 ... 2^32 - 1 is a stream of its own.
  constexpr std::int64_t kMaxSeed = 4'294'967'295;
  try {
    s.seed = static_cast<std::uint64_t>(root.integer("seed", 1, 1, kMaxSeed));
  } catch (const SceneError& e) {
    throw SceneError(std::string(e.what()) +
                     " (the random generator, GSL's MT19937, uses only a seed's low 32 bits and takes 0 for 4357: "
                     "0 and larger seeds would repeat the numbers of a seed in that range)");
  }

  read_time(root.map("time"), s);
  s.system.gravity_m_s2 = root.vec3("gravity", s.system.gravity_m_s2, "m/s^2");

  const std::string rolling = rolling_model(root);
  read_particles(root.map("particles"), s, rolling);
  double max_radius = 0.5 * s.particle_diameter_m * (1 + s.diameter_spread);
  for (const auto& q : s.particles) max_radius = std::max(max_radius, q.radius_m);
  read_neighbor(root.map("neighbor"), s);
  read_container(root.map("container"), s, max_radius);
  read_walls(root.map("walls"), s, rolling);
  read_contact(root.map("contact"), s.system.contact, s.system.particle_material, s.system.wall_material);
  read_check(root.map("check"), s);
  read_feeding(root.map("feeding"), s);
  read_measure(root.map("measure"), s);
  read_output(root.map("output"), s);
  check_plain_run_keys(s);
  root.finish();
  // After the unknown keys: a misspelt `feeding` map would otherwise be told to be a plain run.
  check_feeding_keys_of_a_plain_run(s);

  check_explicit_particles(s);
  check_time_step(s);
  return s;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = load_yaml_file(path);
  for (const auto& o : overrides) apply_override(root, o);
  try {
    return parse_scene(root);
  } catch (const SceneError& e) {
    throw SceneError(path + ": " + e.what());
  }
}

std::vector<std::string> scene_warnings(const Scene& s) {
  std::vector<std::string> warnings;
  const DerivedScales sc = derived_scales(s);
  // A step below the stability limit but above 0.3 T_R resolves a contact in few steps. dem check alone said so,
  // and dem run, which a user may run without dem check, took dt = 0.93 T_R silently (the demo silo cut to 1500
  // spheres in 3 batches: no batch settled within 0.5 s, and the bottom stress came out 19% below dt = 0.196 T_R's).
  if (sc.dt_over_rayleigh > kWarnStepOverRayleighTime)
    warnings.push_back("time.step = " + fmt(s.system.dt_s) + " s is " + fmt(sc.dt_over_rayleigh) +
                       " Rayleigh times (T_R = " + fmt(sc.rayleigh_time_s) + " s of the smallest spheres); above " +
                       fmt(kWarnStepOverRayleighTime) + " T_R contacts are poorly resolved (the study's scenes step " +
                       fmt(kStudyStepOverRayleighTime) + " T_R, " +
                       fmt(kStudyStepOverRayleighTime * sc.rayleigh_time_s) + " s here)");
  // A feeding scene stepped far below the study's fraction: each batch takes at least feeding.settle.min_time and
  // perhaps max_time in steps of it, and nothing is printed before the first batch ends (time.step = 1e-9 s, a
  // step in ms read as s or a typo, ran the base cylinder for minutes without a word, 2.4e8 steps to its first batch).
  if (s.feeding.enabled && sc.dt_over_rayleigh < kWarnFeedingStepBelowRayleighTime)
    warnings.push_back("time.step = " + fmt(s.system.dt_s) + " s is " + fmt(sc.dt_over_rayleigh) +
                       " Rayleigh times (T_R = " + fmt(sc.rayleigh_time_s) + " s), " +
                       fmt(kStudyStepOverRayleighTime / sc.dt_over_rayleigh) + " times smaller than the study's " +
                       fmt(kStudyStepOverRayleighTime) + " T_R: each batch settles for at least " +
                       fmt(std::ceil(s.feeding.settle.min_time_s / s.system.dt_s)) + " and at most " +
                       fmt(std::ceil(s.feeding.settle.max_time_s / s.system.dt_s)) +
                       " steps (feeding.settle.min_time, max_time), and progress is printed only when a batch ends");
  // Fed spheres launched faster than check.impact_speed: the stability limit and the maximum overlap were checked
  // at a speed the first batch exceeds before it falls (initial_velocity [0, 0, -50] m/s passed dem check and blew
  // up at t = 1e-4 s with an overlap of 87 % of the radius).
  if (s.feeding.enabled && s.feeding.initial_velocity_m_s.norm() > s.impact_speed_m_s)
    warnings.push_back("feeding.initial_velocity has speed " + fmt(s.feeding.initial_velocity_m_s.norm()) +
                       " m/s, above check.impact_speed = " + fmt(s.impact_speed_m_s) + " m/s, the speed the stability " +
                       "limit and the maximum overlap are checked at: set check.impact_speed to the fed spheres' " +
                       "impact speed at least (docs/scene.md, feeding)");
  // A step at or above the stability limit that time.allow_unstable lets through: the 0.3 T_R warning above said
  // only that contacts were poorly resolved (dt = 11.6 T_R ran with that word alone and blew up in its first batch).
  if (s.allow_unstable_dt && !(s.system.dt_s < sc.critical_dt_s))
    warnings.push_back("time.step = " + fmt(s.system.dt_s) + " s is at or above the stability limit " +
                       fmt(sc.critical_dt_s) + " s (" + fmt(s.system.dt_s / sc.critical_dt_s) +
                       " times it), run only because time.allow_unstable is true: a contact's integration grows " +
                       "without bound, and the run is likely to stop as a blow-up (exit 2)");
  // A rolling-resistance length beyond the smallest radius: a sphere then rests on any incline up to
  // tan(theta) = mu_r / R > 1 (docs/physics.md §2.5, V9), a resistance no rolling sphere has; most likely a value in
  // mm or a coefficient mu_r / R written as the length. rolling_friction = 1 m ran with no word.
  {
    double smallest_radius = 0.5 * s.particle_diameter_m * (1 - s.diameter_spread);
    for (const auto& q : s.particles) smallest_radius = std::min(smallest_radius, q.radius_m);
    const std::pair<const char*, double> lengths[] = {
        {"particles.material.rolling_friction", s.system.particle_material.rolling_friction_m},
        {"walls.material.rolling_friction", s.system.wall_material.rolling_friction_m}};
    for (const auto& [key, mu_r] : lengths)
      if (mu_r > smallest_radius && (key == lengths[0].first || mu_r != lengths[0].second))  // the wall's once
        warnings.push_back(std::string(key) + " = " + fmt(mu_r) + " m is " + fmt(mu_r / smallest_radius) +
                           " times the smallest radius " + fmt(smallest_radius) + " m: a rolling-resistance length " +
                           "above the radius holds a sphere on inclines steeper than 45 degrees (tan theta = mu_r/R, " +
                           "docs/physics.md §2.5); it is a length in m (the paper's \"0.003\" is 0.003 mm = 3e-6 m)");
  }
  // A fill height that max_batches batches cannot reach: the run fed every batch and only then warned that the
  // height was not reached (fill_height = 100 m in D = 8 d with batches of 100). The reach is taken generously: the
  // column of the most spheres at a mean packing fraction of 0.35, below every poured packing of the study's
  // containers (600 spheres in D = 8 d: 0.57 over the whole column, its floor and surface layers included); a container narrower than
  // 3 largest diameters, where a column can be looser still (single file: 2/3 (d/D)^2), takes one largest diameter
  // per sphere, the tallest a resting pile can be.
  if (s.feeding.enabled && s.feeding.by_fill_height() && s.system.container.cross_section_m2() > 0) {
    constexpr double kLoosestPouredPacking = 0.35;
    const Container& box = s.system.container;
    const double d = s.particle_diameter_m, d_max = d * (1 + s.diameter_spread);
    const double narrowest = box.cylinder() ? 2 * box.cylinder_radius_m : std::min(box.period_m.x(), box.period_m.y());
    const double most = static_cast<double>(s.feeding.batches) * static_cast<double>(s.feeding.batch_size);
    const double mean_volume = M_PI / 6 * d * d * d * (1 + s.diameter_spread * s.diameter_spread);
    const bool wide = narrowest >= 3 * d_max;
    const double reach = wide ? most * mean_volume / (box.cross_section_m2() * kLoosestPouredPacking) + d_max
                              : most * d_max;
    if (s.feeding.fill_height_m > reach)
      warnings.push_back("feeding.fill_height = " + fmt(s.feeding.fill_height_m) + " m cannot be reached: " +
                         "feeding.max_batches = " + std::to_string(s.feeding.batches) + " batches of " +
                         "feeding.batch_size = " + std::to_string(s.feeding.batch_size) + " spheres fill at most " +
                         "about " + fmt(reach) + " m of this container (" +
                         (wide ? "at a packing fraction of 0.35, looser than a poured packing of spheres, plus one largest "
                                 "diameter"
                               : "one largest diameter per sphere") +
                         "); the run will feed every batch and end below the height (raise max_batches or " +
                         "batch_size)");
  }
  // Snapshots are taken at whole steps, at least one step apart (docs/scene.md, output.sample_interval).
  if (!s.feeding.enabled && s.output.sample_interval_s > 0 && s.output.sample_interval_s < s.system.dt_s)
    warnings.push_back("output.sample_interval is " + fmt(s.output.sample_interval_s) + " s, below time.step = " +
                       fmt(s.system.dt_s) + " s: a snapshot is written every step");
  // A window (plus the check that starts it) longer than max_time: the criterion can never hold, and every batch
  // runs to max_time and is recorded unsettled. A warning, not an error: a fixed settling time per batch may
  // be meant.
  if (s.feeding.enabled) {
    const SettleSettings& c = s.feeding.settle;
    const double earliest = c.earliest_acceptance_s(s.system.dt_s), last = c.last_check_s(s.system.dt_s);
    if (earliest > last + 0.5 * s.system.dt_s)
      warnings.push_back("no batch can meet the settling criterion: its floor-force window, feeding.settle.window = " +
                         fmt(c.window_s) + " s with checks every " +
                         fmt(static_cast<double>(c.steps_per_check(s.system.dt_s)) * s.system.dt_s) +
                         " s (feeding.settle.check_interval), is first spanned at the check " + fmt(earliest) +
                         " s after a batch's insertion, and the last check is at " + fmt(last) +
                         " s (the first at or after feeding.settle.max_time = " + fmt(c.max_time_s) +
                         " s): every batch will run to max_time and be recorded unsettled (raise max_time or " +
                         "shorten window)");
  }
  // Hertz overlaps beyond System::max_overlap_fraction of the radius stop a run as a blow-up whatever the step:
  // particles this soft for check.impact_speed (a low Young's modulus, a large diameter at the same modulus)
  // cannot be run at that speed. A warning, not an error: the impacts may be slower than check.impact_speed.
  const double radius = 2 * sc.particle_particle.radius_eff_m;  // the smallest
  const double overlap = std::max(sc.particle_particle.max_overlap_m, sc.particle_wall.max_overlap_m) / radius;
  if (overlap > System::max_overlap_fraction)
    warnings.push_back("the Hertz maximum overlap at check.impact_speed = " + fmt(s.impact_speed_m_s) + " m/s is " +
                       fmt(std::round(1000 * overlap) / 10) + "% of the smallest radius, above the " +
                       fmt(100 * System::max_overlap_fraction) + "% at which a run stops (a blow-up): impacts that fast " +
                       "need stiffer particles (particles.material.youngs_modulus = " +
                       fmt(s.system.particle_material.youngs_modulus_Pa) + " Pa)");
  return warnings;
}

namespace {
YAML::Node vec_node(const Vec3& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (int a = 0; a < 3; ++a) n.push_back(v[a]);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
YAML::Node material_node(const Material& m) {
  YAML::Node n;
  n["youngs_modulus"] = m.youngs_modulus_Pa;
  n["poisson_ratio"] = m.poisson_ratio;
  n["sliding_friction"] = m.sliding_friction;
  n["rolling_friction"] = m.rolling_friction_m;
  return n;
}
}  // namespace

std::string scene_to_yaml(const Scene& s) {
  YAML::Node root;
  root["seed"] = s.seed;
  root["time"]["step"] = s.system.dt_s;
  root["time"]["duration"] = s.duration_s;
  root["time"]["allow_unstable"] = s.allow_unstable_dt;
  root["gravity"] = vec_node(s.system.gravity_m_s2);
  YAML::Node p;
  p["density"] = s.particle_density_kg_m3;
  p["diameter"] = s.particle_diameter_m;
  p["diameter_spread"] = s.diameter_spread;
  p["material"] = material_node(s.system.particle_material);
  if (!s.particles.empty()) {
    YAML::Node list(YAML::NodeType::Sequence);
    for (const auto& q : s.particles) {
      YAML::Node e;
      e["position"] = vec_node(q.position_m);
      e["velocity"] = vec_node(q.velocity_m_s);
      e["angular_velocity"] = vec_node(q.angular_velocity_rad_s);
      e["radius"] = q.radius_m;
      list.push_back(e);
    }
    p["list"] = list;
  }
  root["particles"] = p;
  root["walls"]["material"] = material_node(s.system.wall_material);
  root["neighbor"]["skin"] = s.system.skin_m;
  const Container& box = s.system.container;
  YAML::Node c;
  c["floor"] = box.floor;
  c["side"] = box.cylinder() ? "cylinder" : box.periodic() ? "periodic" : "none";
  if (box.cylinder()) c["diameter"] = 2 * box.cylinder_radius_m;
  if (box.periodic()) {
    YAML::Node b(YAML::NodeType::Sequence);
    b.push_back(box.period_m.x());
    b.push_back(box.period_m.y());
    b.SetStyle(YAML::EmitterStyle::Flow);
    c["box"] = b;
    c["period_z"] = box.period_m.z();
  }
  root["container"] = c;
  const ContactModelSettings& cm = s.system.contact;
  YAML::Node contact;
  // The names are the registry's (read_contact accepts only those).
  contact["normal"]["model"] = normal_law(cm.normal).name;
  contact["normal"]["dissipation_time"] = cm.dissipation_time_s;
  contact["normal"]["damping_prefactor"] = cm.damping_prefactor;
  contact["normal"]["restitution"] = cm.restitution;
  contact["tangential"]["model"] = tangential_law(cm.tangential).name;
  contact["tangential"]["damping_ratio"] = cm.tangential_damping_ratio;
  // Written only when it is not the default: every run before the key existed used the radius, so an absent key
  // reads as "radius" exactly, and a default run's resolved scene stays what an older dem wrote (a resume of a
  // finished or checkpointed run of the older dem is not refused as a changed scene, and the pipeline's
  // --restart-if-changed does not rerun it).
  if (cm.lever_arm != kLeverArmRadius) contact["tangential"]["lever_arm"] = cm.lever_arm;
  contact["rolling"]["model"] = rolling_law(cm.rolling).name;
  root["contact"] = contact;
  root["check"]["impact_speed"] = s.impact_speed_m_s;
  if (s.feeding.enabled) {
    const FeedingSettings& f = s.feeding;
    YAML::Node fd;
    if (f.by_fill_height()) {
      fd["fill_height"] = f.fill_height_m;
      fd["max_batches"] = f.batches;
    } else {
      fd["particles"] = f.total_particles;
    }
    if (f.batch_size > 0) fd["batch_size"] = f.batch_size;
    else fd["batches"] = f.batches;
    fd["insertion_gap"] = f.insertion_gap_m;
    fd["insertion_packing"] = f.packing_of_insertion;
    fd["initial_velocity"] = vec_node(f.initial_velocity_m_s);
    fd["settle"]["kinetic_energy"] = f.settle.kinetic_energy_per_mgd;
    fd["settle"]["force_tolerance"] = f.settle.force_tolerance;
    fd["settle"]["window"] = f.settle.window_s;
    fd["settle"]["min_time"] = f.settle.min_time_s;
    fd["settle"]["max_time"] = f.settle.max_time_s;
    fd["settle"]["check_interval"] = f.settle.check_interval_s;
    root["feeding"] = fd;
  }
  root["measure"]["slab_height"] = s.measure.slab_height_m;
  root["output"]["sample_interval"] = s.output.sample_interval_s;
  YAML::Node times(YAML::NodeType::Sequence);
  for (double t : s.output.sample_times_s) times.push_back(t);
  times.SetStyle(YAML::EmitterStyle::Flow);
  root["output"]["sample_times"] = times;
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  return std::string(e.c_str()) + "\n";
}

namespace {
// A scalar as a message shows it: a number with a fraction or an exponent in its shortest form that reads back
// as the same double (scene_to_yaml writes 17 digits: 0.29999999999999999 is 0.3), anything else as written.
// Distinct doubles stay distinct, so comparing these texts compares the values exactly.
std::string scalar_text(const std::string& v) {
  if (v.find_first_of(".eE") == std::string::npos) return v;
  double x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || end != v.data() + v.size()) return v;
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

// The leaves of a scene tree as (dotted key, value text), in the tree's order. A list of scalars (a vector,
// output.sample_times) is one value, "[a, b, c]"; a list of maps is indexed, key[i].
void flatten_scene(const YAML::Node& n, const std::string& key, std::vector<std::pair<std::string, std::string>>& out) {
  if (n.IsMap()) {
    for (const auto& kv : n) {
      const std::string k = kv.first.Scalar();
      flatten_scene(kv.second, key.empty() ? k : key + "." + k, out);
    }
  } else if (n.IsSequence() && std::all_of(n.begin(), n.end(), [](const YAML::Node& e) { return e.IsScalar(); })) {
    std::string v = "[";
    for (std::size_t i = 0; i < n.size(); ++i) v += (i > 0 ? ", " : "") + scalar_text(n[i].Scalar());
    out.emplace_back(key, v + "]");
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) flatten_scene(n[i], key + "[" + std::to_string(i) + "]", out);
  } else {
    out.emplace_back(key, n.IsScalar() ? scalar_text(n.Scalar()) : "(null)");
  }
}
std::vector<std::pair<std::string, std::string>> scene_leaves(const std::string& yaml) {
  std::vector<std::pair<std::string, std::string>> out;
  flatten_scene(YAML::Load(yaml), "", out);
  return out;
}
}  // namespace

std::vector<SceneChange> scene_changes(const std::string& old_yaml, const std::string& new_yaml) {
  std::vector<SceneChange> changes;
  if (old_yaml == new_yaml) return changes;
  const auto old_leaves = scene_leaves(old_yaml), new_leaves = scene_leaves(new_yaml);
  const std::map<std::string, std::string> old_map(old_leaves.begin(), old_leaves.end());
  const std::map<std::string, std::string> new_map(new_leaves.begin(), new_leaves.end());
  const std::string absent = "(absent)";
  for (const auto& [key, value] : old_leaves) {
    const auto it = new_map.find(key);
    if (it == new_map.end()) changes.push_back({key, value, absent});
    else if (it->second != value) changes.push_back({key, value, it->second});
  }
  for (const auto& [key, value] : new_leaves)
    if (!old_map.contains(key)) changes.push_back({key, absent, value});
  return changes;
}

bool affects_feeding_state(const std::string& key) {
  static const std::vector<std::string> kNot = {"time.duration", "time.allow_unstable", "check.impact_speed",
                                                "measure.slab_height"};
  if (key.rfind("output.", 0) == 0) return false;
  return std::find(kNot.begin(), kNot.end(), key) == kNot.end();
}

System make_system(const Scene& scene) {
  System system(scene.system);
  const std::int64_t fed = scene.feeding.by_fill_height() ? scene.feeding.batch_size : scene.feeding.total_particles;
  system.particles().reserve(scene.particles.size() + static_cast<std::size_t>(fed));
  for (const auto& q : scene.particles)
    system.add_particle(q.position_m, q.velocity_m_s, q.angular_velocity_rad_s, q.radius_m,
                        scene.particle_density_kg_m3);
  return system;
}

}  // namespace dem
