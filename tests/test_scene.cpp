// Unit tests of the strict scene reader: defaults, validation errors that name the key path, overrides,
// and the resolved-scene round trip (the program tests check the same errors through `dem`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "law/scales.hpp"
#include "protocol/insertion.hpp"
#include "scene/scene.hpp"

namespace dem {
namespace {

Scene parse(const std::string& yaml) { return parse_scene(YAML::Load(yaml)); }

// Expects a SceneError whose message contains the key path (quoted as the reader quotes it) and `also`.
void expect_error(const std::string& yaml, const std::string& key_path, const std::string& also = "") {
  try {
    parse(yaml);
    ADD_FAILURE() << "no error for:\n" << yaml;
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'" + key_path + "'"), std::string::npos) << msg;
    if (!also.empty()) {
      EXPECT_NE(msg.find(also), std::string::npos) << msg;
    }
  }
}

TEST(Scene, EmptySceneHasThePaperDefaults) {
  const Scene s = parse("{}");
  EXPECT_EQ(s.system.dt_s, 1.69e-5);
  EXPECT_EQ(s.system.gravity_m_s2, Vec3(0, 0, -9.81));
  EXPECT_EQ(s.particle_density_kg_m3, 2500);
  EXPECT_EQ(s.particle_diameter_m, 2e-3);
  EXPECT_EQ(s.system.particle_material.youngs_modulus_Pa, 1e7);
  EXPECT_EQ(s.system.particle_material.poisson_ratio, 0.29);
  EXPECT_EQ(s.system.particle_material.sliding_friction, 0.3);
  EXPECT_EQ(s.system.particle_material.rolling_friction_m, 3e-6);
  EXPECT_EQ(s.system.wall_material.sliding_friction, 0.3);  // walls default to the particle material
  EXPECT_EQ(s.system.contact.dissipation_time_s, 2e-5);
  EXPECT_EQ(s.system.contact.damping_prefactor, 1.5);
  EXPECT_EQ(s.system.contact.rolling, "own_omega");
  EXPECT_TRUE(s.system.container.floor);
  EXPECT_EQ(s.system.container.side, SideWall::None);
  EXPECT_DOUBLE_EQ(s.system.skin_m, 0.2 * 2e-3);
  EXPECT_FALSE(s.feeding.enabled);
  EXPECT_DOUBLE_EQ(s.measure.slab_height_m, 6e-3);
}

TEST(Scene, ReadsAFullScene) {
  const Scene s = parse(R"(
time: {step: 1.0e-6, duration: 0.01}
gravity: [0, 0, 0]
particles:
  density: 2000
  material: {youngs_modulus: 2.0e7, poisson_ratio: 0.25, sliding_friction: 0.5, rolling_friction: 0}
  list:
    - {position: [0, 0, 0.01], velocity: [0.1, 0, 0], radius: 0.5e-3}
    - {position: [0.002, 0, 0.01]}
walls:
  material: {sliding_friction: 0.1}
container: {floor: true, side: cylinder, diameter: 0.04}
contact:
  normal: {model: restitution, restitution: 0.8}
  tangential: {model: linear_spring, damping_ratio: 0.2}
  rolling: {model: relative_omega}
output: {sample_times: [0, 0.005]}
)");
  EXPECT_EQ(s.duration_s, 0.01);
  ASSERT_EQ(s.particles.size(), 2u);
  EXPECT_EQ(s.particles[0].radius_m, 0.5e-3);
  EXPECT_EQ(s.particles[1].radius_m, 1e-3);  // half the default diameter
  EXPECT_EQ(s.particles[0].velocity_m_s, Vec3(0.1, 0, 0));
  EXPECT_EQ(s.system.wall_material.sliding_friction, 0.1);
  EXPECT_EQ(s.system.wall_material.youngs_modulus_Pa, 2e7);  // unspecified wall keys come from the particles
  EXPECT_EQ(s.system.container.side, SideWall::Cylinder);
  EXPECT_EQ(s.system.container.cylinder_radius_m, 0.02);
  EXPECT_EQ(s.system.contact.normal, "restitution");
  EXPECT_EQ(s.system.contact.tangential, "linear_spring");
  EXPECT_EQ(s.system.contact.rolling, "relative_omega");
  EXPECT_EQ(s.output.sample_times_s.size(), 2u);
  const System sys = make_system(s);
  EXPECT_EQ(sys.particles().size(), 2u);
}

TEST(Scene, ErrorsNameTheKeyPath) {
  expect_error("colour: red", "colour", "unknown key");
  expect_error("particles: {materal: {}}", "particles.materal", "unknown key");
  expect_error("time: {step: fast}", "time.step", "'fast'");
  expect_error("time: {allow_unstable: 3}", "time.allow_unstable", "true or false");
  expect_error("gravity: [0, -9.81]", "gravity", "3");
  expect_error("particles: {material: {youngs_modulus: 0}}", "particles.material.youngs_modulus", "> 0");
  expect_error("particles: {material: {youngs_modulus: -1e7}}", "particles.material.youngs_modulus");
  expect_error("particles: {material: {poisson_ratio: 0.5}}", "particles.material.poisson_ratio", "(-1, 0.5)");
  expect_error("particles: {material: {poisson_ratio: -1}}", "particles.material.poisson_ratio");
  expect_error("particles: {material: {sliding_friction: -0.1}}", "particles.material.sliding_friction", ">= 0");
  expect_error("walls: {material: {sliding_friction: -0.1}}", "walls.material.sliding_friction");
  expect_error("time: {step: 0}", "time.step", "> 0");
  expect_error("time: {step: -1e-6}", "time.step");
  expect_error("contact: {normal: {model: hooke}}", "contact.normal.model", "viscoelastic");
  expect_error("contact: {normal: {restitution: 1.5}}", "contact.normal.restitution");
  expect_error("container: {side: cylinder}", "container.diameter", "required");
  expect_error("container: {side: periodic, box: [0.001, 0.02]}", "container.box[0]");  // the first side is the short one
  expect_error("container: {diameter: 0.02}", "container.diameter");
  expect_error("particles: {list: [{velocity: [0, 0, 0]}]}", "particles.list[0].position", "required");
  expect_error("particles: {list: [{position: [0, 0, 0.01], mass: 1}]}", "particles.list[0].mass", "unknown key");
  expect_error("feeding: {particles: 100}", "feeding.particles", "side wall");
  expect_error("feeding: {settle: {min_time: 1, max_time: 0.5}}", "feeding.settle.max_time");
}

// Feeding lets batches fall onto the floor and settle there: with gravity 0, upward or horizontal (g_z >= 0)
// no batch could settle (the criterion's kinetic energy is in units of m |g| d, 0/0 at g = 0, and the floor
// and wall must carry the weight -m g_z), and each batch ran to feeding.settle.max_time, up to
// feeding.max_batches of them, in a run that still reported "finished". Refused, naming gravity; a tilted
// gravity with a downward component (an incline) and a plain run without gravity are still accepted.
TEST(Scene, FeedingNeedsADownwardGravity) {
  const std::string feed = "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 100}\n";
  for (const char* g : {"[0, 0, 0]", "[0, 0, 9.81]", "[9.81, 0, 0]"}) {
    SCOPED_TRACE(g);
    expect_error(feed + "gravity: " + g + "\n", "gravity", "downward");
    expect_error("container: {side: cylinder, diameter: 0.02}\nfeeding: {fill_height: 0.01, batch_size: 10}\ngravity: " +
                     std::string(g) + "\n",
                 "gravity", "feeding.fill_height");
  }
  EXPECT_NO_THROW(parse(feed + "gravity: [4.9, 0, -8.5]\n"));
  EXPECT_NO_THROW(parse("gravity: [0, 0, 0]\nparticles: {list: [{position: [0, 0, 0.01]}]}\n"));
}

TEST(Scene, ParticleOutsideTheContainerIsRefused) {
  expect_error("particles: {list: [{position: [0, 0, -0.01]}]}", "particles.list[0].position", "floor");
  expect_error("container: {side: cylinder, diameter: 0.02}\nparticles: {list: [{position: [0.0099, 0, 0.01]}]}",
               "particles.list[0].position", "cylinder");
  // Inside by a little: accepted.
  EXPECT_NO_THROW(parse("container: {side: cylinder, diameter: 0.02}\nparticles: {list: [{position: [0.008, 0, 0.01]}]}"));
  // The limit is an initial wall overlap of 5 % of the radius (1 mm, the default diameter's): 6 % is refused,
  // 4 % accepted, on the floor (centre 0.94 and 0.96 mm up) and at the cylinder wall (R = 10 mm).
  expect_error("particles: {list: [{position: [0, 0, 0.00094]}]}", "particles.list[0].position", "floor");
  EXPECT_NO_THROW(parse("particles: {list: [{position: [0, 0, 0.00096]}]}"));
  expect_error("container: {side: cylinder, diameter: 0.02}\nparticles: {list: [{position: [0.00906, 0, 0.01]}]}",
               "particles.list[0].position", "cylinder");
  EXPECT_NO_THROW(parse("container: {side: cylinder, diameter: 0.02}\nparticles: {list: [{position: [0.00904, 0, 0.01]}]}"));
}

// The stability limit of the paper's material at 1 m/s is 8.3e-5 s (the damped particle-particle normal
// mode at check.impact_speed); 2e-4 s is above it.
TEST(Scene, UnstableStepIsRefusedUnlessAllowed) {
  expect_error("time: {step: 2.0e-4}", "time.step", "stability limit");
  EXPECT_NO_THROW(parse("time: {step: 2.0e-4, allow_unstable: true}"));
  // A higher impact speed lowers the limit: 5.5e-5 s passes at 1 m/s (5.95e-5 s) but not at 10 m/s (3.75e-5 s,
  // the sticking tangential mode's, omega ~ v^{1/5}).
  EXPECT_NO_THROW(parse("time: {step: 5.5e-5}"));
  expect_error("time: {step: 5.5e-5}\ncheck: {impact_speed: 10}", "time.step");
}

// docs/scene.md, "Blow-up detection": at 2 m/s the Hertz maximum overlap (15 m* v^2/(16 E* sqrt(R*)))^(2/5) of the
// paper's material is 6.05 % of d between two spheres and 6.95 % against a wall of the same material (m* = m,
// R* = R), 12 % and 14 % of R: about half the 25 % of R at which a run is stopped. (The page said "< 6 % of d",
// which both exceed.) Tolerance 0.05 % of d: the doc quotes two digits.
TEST(Scene, ImpactOverlapsAtTwoMetresPerSecondAreHalfTheBlowUpThreshold) {
  const DerivedScales sc = derived_scales(parse("check: {impact_speed: 2}"));
  EXPECT_NEAR(sc.particle_particle.max_overlap_m / 2e-3, 0.0605, 0.0005);
  EXPECT_NEAR(sc.particle_wall.max_overlap_m / 2e-3, 0.0695, 0.0005);
}

// The limit is the smaller of the normal and the sticking tangential mode's bounds (docs/physics.md §3). Undamped
// it is 2/omega. The sticking mode is Mindlin's k_t = 8 G* sqrt(R* delta) on the mass m*/3.5 (the slip also turns
// the spheres: 1/m_i + R_i^2/I_i + 1/m_j + R_j^2/I_j = 3.5/m* with I = (2/5) m R^2, and 3.5/m on a wall), so
// omega_t^2/omega_n^2 = 3.5 k_t/k_n = 3.5 * 2(1 - nu)/(2 - nu) for like materials: 2.906 at the paper's nu = 0.29,
// whose undamped limit is sqrt((2 - nu)/(7(1 - nu))) = 0.5866 of the normal mode's, 4.586 at nu = -0.9 (0.4670).
// Without friction there is no tangential mode and the limit is the normal 2/omega, bit for bit the value dem
// check printed before damping and the tangential mode were counted (0.0001014552534469444 s, `dem check --json`
// of study/scenes/cylinder.yaml at A = 0). A step between the new limit and the one that took the tangential spring
// on m* alone (sqrt(3.5) higher; at nu = -0.9 0.95 of the normal mode's, which blew up a fill: tests/test_extremes.cpp)
// is refused naming the tangential mode.
TEST(Scene, StabilityLimitCountsTheStifferOfTheNormalAndTangentialModes) {
  auto normal_limit = [](const ContactScales& c) {
    return 2.0 / std::sqrt(1.5 * c.hertz_constant * std::sqrt(c.max_overlap_m) / c.mass_eff_kg);
  };
  const std::string frictionless = "particles: {material: {sliding_friction: 0}}\nwalls: {material: {sliding_friction: 0}}\n";
  const DerivedScales normal_only =
      derived_scales(parse("time: {step: 1.0e-5}\ncontact: {normal: {dissipation_time: 0}}\n" + frictionless));
  EXPECT_EQ(normal_only.critical_dt_s, 0.0001014552534469444);
  for (const ContactScales* c : {&normal_only.particle_particle, &normal_only.particle_wall}) {
    EXPECT_FALSE(c->tangential_mode_limits);
    // The normal mode's 2/omega, omega^2 = (3/2) k_H sqrt(delta_max) / m* (docs/physics.md §3); only rounding
    // separates the two sides (a few ulp of each square root).
    EXPECT_NEAR(c->critical_dt_s / normal_limit(*c), 1.0, 1e-13);
  }
  EXPECT_EQ(normal_only.critical_dt_s,
            std::min(normal_only.particle_particle.critical_dt_s, normal_only.particle_wall.critical_dt_s));

  auto step = [](double dt) {
    std::ostringstream y;
    y.precision(17);
    y << "time: {step: " << dt << "}\n";
    return y.str();
  };
  for (const double nu : {0.29, -0.9}) {
    SCOPED_TRACE("nu = " + std::to_string(nu));
    auto material = [nu](double mu) {
      std::ostringstream m;
      m << "particles: {material: {poisson_ratio: " << nu << ", sliding_friction: " << mu
        << "}}\nwalls: {material: {poisson_ratio: " << nu << ", sliding_friction: " << mu
        << "}}\ncontact: {normal: {dissipation_time: 0}}\n";
      return m.str();
    };
    const std::string frictional = material(0.3);
    const DerivedScales sc = derived_scales(parse("time: {step: 1.0e-6}\n" + frictional));
    const double ratio = std::sqrt((2 - nu) / (7 * (1 - nu)));  // 2/omega_t over 2/omega_n
    for (const ContactScales* c : {&sc.particle_particle, &sc.particle_wall}) {
      EXPECT_TRUE(c->tangential_mode_limits);
      // Only rounding separates the two sides (a few ulp of each square root).
      EXPECT_NEAR(c->critical_dt_s / normal_limit(*c), ratio, 1e-13);
    }
    // Between the rotation-aware limit and the one without the rotation (sqrt(3.5) above it): refused.
    const double old_limit = std::min(std::sqrt(3.5) * sc.critical_dt_s, normal_limit(sc.particle_particle));
    expect_error(step(0.5 * (sc.critical_dt_s + old_limit)) + frictional, "time.step", "tangential");
    EXPECT_NO_THROW(parse(step(0.99 * sc.critical_dt_s) + frictional));
    // Without friction there is no tangential mode: the normal mode's limit again.
    const DerivedScales none = derived_scales(parse("time: {step: 1.0e-6}\n" + material(0)));
    EXPECT_FALSE(none.particle_particle.tangential_mode_limits);
    EXPECT_FALSE(none.particle_wall.tangential_mode_limits);
    EXPECT_NEAR(none.critical_dt_s / normal_limit(none.particle_particle), 1.0, 1e-13);
  }
}

// The paper's material at its damping (A = 2e-5 s, 1 m/s), written out from the material alone (E = 1e7 Pa,
// nu = 0.29, rho = 2500 kg/m^3, R = 1 mm): for two spheres m* = m/2, R* = R/2, E* = E/(2(1 - nu^2)),
// G* = G/(2(2 - nu)), delta_max = (15 m* v^2/(16 E* sqrt(R*)))^{2/5}, k_t = 8 G* sqrt(R* delta_max); the sticking
// mode's 2/sqrt(3.5 k_t/m*) = 5.951e-5 s = 0.689 T_R is below the damped normal mode's 0.966 T_R (zeta_n = 0.197),
// and the limit; T_R = pi R sqrt(rho/G)/(0.1631 nu + 0.8766). Tolerance 1e-9: rounding of the two evaluations.
// The packings of bench/sticking_onset.py start chattering at 0.8 T_R (docs/physics.md §3), which the old limit
// (0.966 T_R) accepted and this one refuses.
TEST(Scene, StabilityLimitOfThePaperIsTheStickingModesFromTheMaterial) {
  auto step_yaml = [](double dt) {
    std::ostringstream y;
    y.precision(17);
    y << "time: {step: " << dt << "}";
    return y.str();
  };
  const DerivedScales sc = derived_scales(parse("time: {step: 1.0e-5}"));
  const double e = 1e7, nu = 0.29, rho = 2500, r = 1e-3, v = 1.0;
  const double g = e / (2 * (1 + nu));
  const double mass = rho * 4.0 / 3.0 * M_PI * r * r * r;
  const double m_eff = mass / 2, r_eff = r / 2, e_eff = e / (2 * (1 - nu * nu)), g_eff = g / (2 * (2 - nu));
  const double delta = std::pow(15 * m_eff * v * v / (16 * e_eff * std::sqrt(r_eff)), 0.4);
  const double k_t = 8 * g_eff * std::sqrt(r_eff * delta);
  const double limit = 2 / std::sqrt(3.5 * k_t / m_eff);
  const double rayleigh = M_PI * r * std::sqrt(rho / g) / (0.1631 * nu + 0.8766);
  EXPECT_NEAR(sc.critical_dt_s / limit, 1.0, 1e-9);
  EXPECT_NEAR(sc.rayleigh_time_s / rayleigh, 1.0, 1e-12);
  EXPECT_TRUE(sc.particle_particle.tangential_mode_limits);
  EXPECT_NEAR(limit / rayleigh, 0.689, 0.0005);
  expect_error(step_yaml(0.8 * rayleigh), "time.step", "sticking tangential");
  EXPECT_NO_THROW(parse(step_yaml(0.68 * rayleigh)));
}

// Polydisperse scenes: the stability limit is that of the smallest spheres (docs/scene.md, "Stability limit").
// Undamped (A = 0, no tangential damping), every Hertz scale of a contact at a fixed impact speed, density and
// material is proportional to the radius: delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) ~ R, k_n = (3/2)
// k_H sqrt(delta_max) ~ R, m* ~ R^3, so 2/omega ~ R. The pair of two smallest spheres is the stiffest pair:
// for radii R and lambda R, (m*^2/R*) / m_R^2 R^-1 = lambda^5 (1 + lambda) / (1 + lambda^3)^2, 1/2 at
// lambda = 1 and larger above. So a spread s sets the limit at (1 - s) of the equal spheres' (only rounding
// separates the two), a listed particle smaller still sets it by its own radius, and a step between the
// smallest and the nominal sphere's limit is refused.
TEST(Scene, StabilityLimitIsTheSmallestSpheres) {
  const std::string undamped = "time: {step: 1.0e-6}\ncontact: {normal: {dissipation_time: 0}}\n";
  // A spread is the fed particles' (a plain run refuses it, KeysOnlyTheFeedingReads).
  const std::string fed = "container: {side: cylinder, diameter: 0.04}\nfeeding: {particles: 10}\n";
  const DerivedScales equal = derived_scales(parse(undamped));
  const DerivedScales spread = derived_scales(parse(undamped + fed + "particles: {diameter_spread: 0.5}"));
  EXPECT_NEAR(spread.critical_dt_s / equal.critical_dt_s, 0.5, 1e-12);
  EXPECT_NEAR(spread.rayleigh_time_s / equal.rayleigh_time_s, 0.5, 1e-12);
  EXPECT_NEAR(spread.particle_particle.radius_eff_m, 0.5 * 0.5e-3, 1e-18);  // R* = R_min / 2, R_min = 0.5 mm
  const DerivedScales listed = derived_scales(
      parse(undamped + fed + "particles: {diameter_spread: 0.5, list: [{position: [0, 0, 0.01], radius: 2.5e-4}]}"));
  EXPECT_NEAR(listed.critical_dt_s / equal.critical_dt_s, 0.25, 1e-12);
  std::ostringstream between;
  between.precision(17);
  between << "time: {step: " << 0.75 * equal.critical_dt_s << "}\ncontact: {normal: {dissipation_time: 0}}\n";
  EXPECT_NO_THROW(parse(between.str()));
  expect_error(between.str() + fed + "particles: {diameter_spread: 0.5}", "time.step", "stability limit");
  // The refusal names the spheres that set the limit and a step that passes: a user who widened the spread (or
  // changed E or the density) saw the Rayleigh time fall without a word on why, nor a step to give instead.
  // 0.196 T_R is the study's fraction (study/scenes/cylinder.yaml: 1.69e-5 s for T_R = 8.636e-5 s), the
  // constant StudyScenesStepTheQuotedFraction checks against the study's scenes.
  std::ostringstream tr;
  tr.precision(10);
  tr << "Rayleigh time " << spread.rayleigh_time_s << " s of the smallest spheres, diameter 0.001 m = "
     << "particles.diameter 0.002 m x (1 - particles.diameter_spread 0.5), the stability limit falling with it; the study's "
     << "scenes step " << kStudyStepOverRayleighTime << " Rayleigh times, "
     << kStudyStepOverRayleighTime * spread.rayleigh_time_s << " s here";
  expect_error(between.str() + fed + "particles: {diameter_spread: 0.5}", "time.step", tr.str());
}

// The refused step's message quotes the study's fraction, kStudyStepOverRayleighTime, and the step it gives for the
// refused scene: the constant must be what every study scene steps, read as the engine reads it (load_scene, then
// the Rayleigh time of derived_scales), or the message lies. Tolerance: half a unit of the constant's last figure,
// 5e-4, the precision the message quotes it to and the one the scenes state it to (their comment on time.step,
// "(= 0.196 Rayleigh times)"; checked to read the constant too). The scenes give their step to three figures as
// well (1.69e-5 s): one unit of its last figure is 1.16e-3 T_R, wider than the window of 1e-3, so a step changed
// at its stated precision leaves it whichever way (1.70e-5 s: 0.1969; 1.68e-5 s: 0.1945), as does a material
// or a diameter changed by a few percent (shown below on the cylinder scene). A study scene whose fraction is
// not the constant's fails here, naming the scene and its fraction.
TEST(Scene, StudyScenesStepTheQuotedFraction) {
  const double tolerance = 0.5e-3;
  auto fraction = [](const Scene& s) { return s.system.dt_s / derived_scales(s).rayleigh_time_s; };
  const std::filesystem::path dir = std::filesystem::path(JANSSEN_SOURCE_DIR) / "study" / "scenes";
  const std::regex stated(R"(step:[^#\n]*#[^\n]*\(= ([0-9.]+) Rayleigh times\))");
  std::ostringstream constant_text;
  constant_text << kStudyStepOverRayleighTime;
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    ++scenes;
    const std::string path = entry.path().string();
    const double f = fraction(load_scene(path));
    EXPECT_LE(std::abs(f - kStudyStepOverRayleighTime), tolerance)
        << path << " steps " << f << " Rayleigh times, not the " << kStudyStepOverRayleighTime
        << " that a refused step's message quotes (kStudyStepOverRayleighTime, src/dem/scene/scene.hpp)";
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    std::smatch m;
    const std::string t = text.str();
    if (std::regex_search(t, m, stated)) {
      EXPECT_EQ(m[1].str(), constant_text.str()) << path << ": its time.step comment";
    }
  }
  EXPECT_GE(scenes, 2);  // cylinder.yaml and periodic.yaml at least: the loop found the scenes
  // The rule fails on scenes that step another fraction.
  const std::string cylinder = (dir / "cylinder.yaml").string();
  for (const std::vector<std::string>& changed :
       {std::vector<std::string>{"time.step=1.70e-5"}, std::vector<std::string>{"time.step=1.68e-5"},
        std::vector<std::string>{"particles.material.youngs_modulus=1.1e7", "walls.material.youngs_modulus=1.1e7"},
        std::vector<std::string>{"particles.diameter=2.1e-3"}})
    EXPECT_GT(std::abs(fraction(load_scene(cylinder, changed)) - kStudyStepOverRayleighTime), tolerance) << changed[0];
}

// Bad size distributions: a spread outside [0, 0.9] (negative, or a smallest diameter near 0), and sizes that
// do not fit the container (largest diameter d (1 + s) at least the cylinder's, a periodic box under
// 2 (d_max + skin)) are refused naming the key, the value and the range.
TEST(Scene, BadDiameterSpreadIsRefused) {
  expect_error("particles: {diameter_spread: -0.1}", "particles.diameter_spread", "[0, 0.9]");
  expect_error("particles: {diameter_spread: 0.95}", "particles.diameter_spread", "[0, 0.9]");
  expect_error("particles: {diameter_spread: '0.3'}", "particles.diameter_spread");
  // A spread is the fed particles' (a plain run refuses it, KeysOnlyTheFeedingReads): fed ones here.
  const std::string fed = "feeding: {particles: 10}\n";
  EXPECT_NO_THROW(parse(fed + "container: {side: cylinder, diameter: 0.0025}\nparticles: {diameter_spread: 0.2}"));
  expect_error(fed + "container: {side: cylinder, diameter: 0.0025}\nparticles: {diameter_spread: 0.3}",
               "container.diameter", "largest particle (0.0026 m)");
  // d_max = 2.6 mm, skin 0.4 mm: a box needs sides above 6 mm; 5.6 mm is enough for equal spheres.
  EXPECT_NO_THROW(parse(fed + "container: {side: periodic, box: [0.0056, 0.0056]}"));
  expect_error(fed + "container: {side: periodic, box: [0.0056, 0.0056]}\nparticles: {diameter_spread: 0.3}",
               "container.box[0]");
}

// measure.slab_height below d/100 is refused naming the key, the value and the bound (a slab height in the wrong
// unit, 2e-9 for 2 mm, was accepted and would have made ~5e7 slabs at the end of the run); the bound is accepted.
TEST(Scene, SlabHeightBelowAHundredthOfTheDiameterIsRefused) {
  expect_error("measure: {slab_height: 2.0e-9}", "measure.slab_height", "got 2e-09 m, expected a height >= "
               "particles.diameter / 100 = 2e-05 m");
  expect_error("particles: {diameter: 0.004}\nmeasure: {slab_height: 3.0e-5}", "measure.slab_height", "4e-05 m");
  EXPECT_DOUBLE_EQ(parse("measure: {slab_height: 2.0e-5}").measure.slab_height_m, 2e-5);
}

// Each mode's bound counts its damping: velocity Verlet with the dashpot on the half-step velocity is stable
// for omega dt < 2 (sqrt(1 + zeta^2) - zeta) (docs/physics.md §3), the expected values below are that formula
// written out from the scales' stiffness and the law's parameters. Without it the paper's limit was 2/omega =
// 1.01e-4 s, and 300 spheres poured at 0.95 of it blew up at every seed (tests/test_extremes.cpp). The normal
// mode's damping is checked without friction (no tangential mode, which would set the limit at A = 2e-5 s).
TEST(Scene, StabilityLimitCountsTheDamping) {
  const std::string frictionless =
      "\nparticles: {material: {sliding_friction: 0}}\nwalls: {material: {sliding_friction: 0}}";
  auto omega = [](const ContactScales& c) {
    return std::sqrt(1.5 * c.hertz_constant * std::sqrt(c.max_overlap_m) / c.mass_eff_kg);
  };
  auto bound = [](double w, double zeta) { return 2.0 * (std::sqrt(1 + zeta * zeta) - zeta) / w; };
  // Viscoelastic: the dashpot k_H p A sqrt(delta) = (2/3) p A k_n, zeta_n = p A omega_n / 3.
  for (const double a : {2e-5, 1e-3}) {
    std::ostringstream y;
    y << "time: {step: 1.0e-8}\ncontact: {normal: {dissipation_time: " << a << ", damping_prefactor: 1.5}}"
      << frictionless;
    const DerivedScales sc = derived_scales(parse(y.str()));
    for (const ContactScales* c : {&sc.particle_particle, &sc.particle_wall}) {
      const double zeta = 1.5 * a * omega(*c) / 3;
      EXPECT_NEAR(c->normal_damping_ratio / zeta, 1.0, 1e-13);
      // 1e-9: the two forms of the bound (with and without the cancellation) differ by rounding only.
      EXPECT_NEAR(c->critical_dt_s / bound(omega(*c), zeta), 1.0, 1e-9);
    }
  }
  // The paper's: zeta_n = 0.197 for the particle pair at 1 m/s, a normal limit of 0.822 of 2/omega (with friction
  // the sticking tangential mode's 0.587 sets it: StabilityLimitOfThePaperIsTheStickingModesFromTheMaterial).
  const DerivedScales paper = derived_scales(parse("time: {step: 1.0e-5}" + frictionless));
  EXPECT_NEAR(paper.particle_particle.normal_damping_ratio, 0.197, 0.001);
  EXPECT_NEAR(paper.critical_dt_s * omega(paper.particle_particle) / 2, 0.822, 0.001);
  EXPECT_EQ(paper.critical_dt_s, paper.particle_particle.critical_dt_s);
  expect_error("time: {step: 9.0e-5}", "time.step", "stability limit");  // below 2/omega, above the bound
  // 500 times the paper's A (1e-2 s: a restitution near 0) limits the step to 5.1e-7 s: the paper's step is
  // refused (forced, a resting sphere blows up: tests/test_extremes.cpp).
  expect_error("contact: {normal: {dissipation_time: 1.0e-2}}", "time.step", "stability limit");
  // Restitution law: gamma_n = 2 sqrt(5/6) |beta| sqrt(k_n m*), zeta_n = sqrt(5/6) |beta|, at any overlap.
  for (const double e : {0.7, 1e-6}) {
    std::ostringstream y;
    y << "time: {step: 1.0e-8}\ncontact: {normal: {model: restitution, restitution: " << e << "}}"
      << frictionless;
    const DerivedScales sc = derived_scales(parse(y.str()));
    const double beta = -std::log(e) / std::sqrt(std::log(e) * std::log(e) + M_PI * M_PI);
    const ContactScales& c = sc.particle_particle;
    EXPECT_NEAR(c.normal_damping_ratio / (std::sqrt(5.0 / 6.0) * beta), 1.0, 1e-13);
    EXPECT_NEAR(c.critical_dt_s / bound(omega(c), std::sqrt(5.0 / 6.0) * beta), 1.0, 1e-9);
  }
  // Tangential damping: the law's dashpot 2 gamma_t sqrt(k_t m*) on the sticking mode's mass m*/3.5 is the
  // damping ratio zeta_t = sqrt(3.5) gamma_t, and omega_t = omega_n sqrt(3.5 * 2(1 - nu)/(2 - nu)) (k_t/k_n = 0.83
  // at nu = 0.29); the undamped normal mode is far above (gamma_t = 1: 0.25 of 2/omega_t).
  const DerivedScales t = derived_scales(
      parse("time: {step: 1.0e-8}\ncontact: {normal: {dissipation_time: 0}, tangential: {damping_ratio: 1}}"));
  EXPECT_TRUE(t.particle_particle.tangential_mode_limits);
  EXPECT_NEAR(t.particle_particle.tangential_damping_ratio, std::sqrt(3.5), 1e-15);
  const double nu = 0.29;
  const double omega_t = omega(t.particle_particle) * std::sqrt(3.5 * 2 * (1 - nu) / (2 - nu));
  EXPECT_NEAR(t.particle_particle.critical_dt_s / bound(omega_t, std::sqrt(3.5)), 1.0, 1e-9);
}

// A key the reader knows may be null (absent) even where it does not read it; an unknown one may not.
TEST(Scene, NullCountsAsAbsentOnlyForKnownKeys) {
  EXPECT_NO_THROW(parse("container: {side: none, diameter: null, box: null, period_z: null}"));
  EXPECT_NO_THROW(parse("time: {step: null}\nparticles: {material: null}"));
  YAML::Node root = YAML::LoadFile(std::string(JANSSEN_SOURCE_DIR) + "/study/scenes/cylinder.yaml");
  // docs/scene.md's example: a count-mode feeding scene turned into a fill-height one.
  for (const char* o : {"feeding.particles=null", "feeding.batches=null", "feeding.fill_height=0.05",
                        "feeding.batch_size=500"})
    apply_override(root, o);
  const Scene s = parse_scene(root);
  EXPECT_TRUE(s.feeding.by_fill_height());
  EXPECT_EQ(s.feeding.batch_size, 500);
  expect_error("time: {duraton: null}", "time.duraton", "unknown key");
  expect_error("particles: {materail: }", "particles.materail", "unknown key");
}

// Distinct seeds are distinct runs. The feeding's generator (protocol/insertion.hpp, GSL's MT19937) takes 0 for
// 4357 and only the low 32 bits of a seed (checked first here, on the generator itself: if that changes, the
// range can grow), so the reader refuses 0 and seeds from 2^32 on, saying why, and accepts 1 and 2^32 - 1.
// (Before: 0 ... 2^53 accepted; seed 0 was the run of seed 4357, and 2^32 + 1 that of seed 1, bitwise.)
TEST(Scene, EverySeedIsAStreamOfItsOwn) {
  auto first_draws = [](std::uint64_t seed) {
    const dem::Rng r = dem::make_rng(seed);
    std::vector<unsigned long> v;
    for (int k = 0; k < 4; ++k) v.push_back(gsl_rng_get(r.get()));
    return v;
  };
  EXPECT_EQ(first_draws(0), first_draws(4357));
  EXPECT_EQ(first_draws(1), first_draws((std::uint64_t{1} << 32) + 1));
  EXPECT_NE(first_draws(1), first_draws(4'294'967'295));
  for (const std::string seed : {"0", "4294967296", "4294967297", "9007199254740992"})
    expect_error("seed: " + seed, "seed", "expected an integer in [1, 4294967295] (the random generator, GSL's MT19937");
  EXPECT_EQ(parse("seed: 1").seed, 1u);
  // Another seed than 1 only in a feeding scene: only the feeding draws (KeysOnlyTheFeedingReads).
  const std::string feeding = "container: {side: cylinder, diameter: 0.04}\nfeeding: {particles: 10}\n";
  EXPECT_EQ(parse(feeding + "seed: 7").seed, 7u);
  EXPECT_EQ(parse(feeding + "seed: 4294967295").seed, 4'294'967'295u);
  EXPECT_EQ(parse("{}").seed, 1u);
}

// The split of feeding.particles into feeding.batches (FeedingSettings::batch_particles, docs/scene.md): the
// batches hold every particle, none more (a count off by one would feed another number than the scene says and
// change every batch after it), and differ by at most one, the larger first. With feeding.batch_size the last
// batch takes the remainder. Integer arithmetic, so the counts are exact.
TEST(Scene, BatchesHoldEveryParticleOnceAndDifferByAtMostOne) {
  for (const std::int64_t total : {1, 7, 10, 12, 100, 5001})
    for (const std::int64_t batches : {1, 2, 3, 4, 7, 10}) {
      if (batches > total) continue;
      FeedingSettings f;
      f.total_particles = total;
      f.batches = batches;
      std::int64_t sum = 0, least = total, most = 0;
      for (std::int64_t b = 0; b < batches; ++b) {
        const std::int64_t n = f.batch_particles(b);
        if (b > 0) {
          EXPECT_LE(n, f.batch_particles(b - 1)) << total << " in " << batches << ", batch " << b;
        }
        sum += n;
        least = std::min(least, n);
        most = std::max(most, n);
      }
      EXPECT_EQ(sum, total) << total << " in " << batches << " batches";
      EXPECT_LE(most - least, 1) << total << " in " << batches << " batches";
    }
  FeedingSettings sized;
  sized.total_particles = 10;
  sized.batch_size = 4;
  EXPECT_EQ(sized.batch_particles(0), 4);
  EXPECT_EQ(sized.batch_particles(1), 4);
  EXPECT_EQ(sized.batch_particles(2), 2);  // the remainder
}

// Quoted scalars are strings: refused where a number or a boolean is expected, taken as they are where a
// string is (a model name, a side).
TEST(Scene, QuotedScalarsAreStrings) {
  expect_error("time: {step: \"1e-5\"}", "time.step", "quoted");
  expect_error("seed: '7'", "seed", "quoted");
  expect_error("time: {allow_unstable: 'false'}", "time.allow_unstable", "quoted");
  const Scene s = parse("container: {side: \"cylinder\", diameter: 0.02}\ncontact: {normal: {model: 'restitution'}}");
  EXPECT_TRUE(s.system.container.cylinder());
  EXPECT_EQ(s.system.contact.normal, "restitution");
  // Nodes built in code carry no tag, and their numbers are read as before.
  YAML::Node root;
  root["time"]["step"] = 1.0e-5;
  EXPECT_EQ(parse_scene(root).system.dt_s, 1.0e-5);
}

// A periodic box spans [-L/2, L/2): listed positions on the lower edge are inside, on the upper one outside.
TEST(Scene, ListedPositionsMustLieInsideThePeriodicBox) {
  const std::string box = "container: {side: periodic, box: [0.01, 0.02]}\n";
  EXPECT_NO_THROW(parse(box + "particles: {list: [{position: [-0.005, -0.01, 0.001]}, {position: [0.0049, 0, 0.001]}]}"));
  expect_error(box + "particles: {list: [{position: [0.005, 0, 0.001]}]}", "particles.list[0].position", "x = 0.005 m");
  expect_error(box + "particles: {list: [{position: [0, -0.0101, 0.001]}]}", "particles.list[0].position", "y = -0.0101 m");
}

// A sample interval below the step writes a snapshot every step: dem check and dem run warn.
TEST(Scene, SampleIntervalBelowTheStepIsWarned) {
  const auto warnings = scene_warnings(parse("time: {step: 1.0e-5}\noutput: {sample_interval: 1.0e-6}"));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("output.sample_interval"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("every step"), std::string::npos) << warnings[0];
  EXPECT_TRUE(scene_warnings(parse("time: {step: 1.0e-5}\noutput: {sample_interval: 1.0e-5}")).empty());
  EXPECT_TRUE(scene_warnings(parse("time: {step: 1.0e-5}")).empty());
}

// A step above 0.3 Rayleigh times (T_R = 8.636e-5 s for the default material and spheres) is warned about by
// scene_warnings, so by dem run too, not only by dem check: 4e-5 s is 0.463 T_R, 2.5e-5 s is 0.289 T_R.
TEST(Scene, StepAboveThreeTenthsOfTheRayleighTimeIsWarned) {
  const auto warnings = scene_warnings(parse("time: {step: 4.0e-5}"));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("time.step = 4e-05 s is 0.463"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("above 0.3 T_R"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("0.196 T_R, 1.6926"), std::string::npos) << warnings[0];
  EXPECT_TRUE(scene_warnings(parse("time: {step: 2.5e-5}")).empty());
}

// A feeding scene stepped below 0.01 T_R (here 1e-9 s, 1.16e-5 T_R) is warned about with the steps a batch takes
// (min_time 0.05 s: 5e7 steps); a plain run at that step (a validation case may want it) and a feeding scene at
// 1e-6 s (0.0116 T_R) are not.
TEST(Scene, AFeedingStepFarBelowTheStudysIsWarned) {
  const std::string fed = "container: {side: cylinder, diameter: 0.04}\nfeeding: {particles: 10}\n";
  const auto warnings = scene_warnings(parse("time: {step: 1.0e-9}\n" + fed));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("time.step = 1e-09 s is 1.1579"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("at least 50000000 and at most 2000000000 steps"), std::string::npos) << warnings[0];
  EXPECT_TRUE(scene_warnings(parse("time: {step: 1.0e-9}")).empty());
  EXPECT_TRUE(scene_warnings(parse("time: {step: 1.0e-6}\n" + fed)).empty());
}

// Fed spheres launched faster than check.impact_speed are warned about (the limit and the overlaps are checked at
// that speed): 5 m/s against the default 1 m/s; 0.5 m/s (the docs' feeding example) and 5 m/s with
// check.impact_speed = 6 m/s are not.
TEST(Scene, AnInitialVelocityAboveTheImpactSpeedIsWarned) {
  const std::string fed = "container: {side: cylinder, diameter: 0.04}\n";
  auto speed_warnings = [&](const std::string& yaml) {
    std::vector<std::string> found;
    for (const std::string& w : scene_warnings(parse(fed + yaml)))
      if (w.find("feeding.initial_velocity") != std::string::npos) found.push_back(w);
    return found;
  };
  const auto w = speed_warnings("feeding: {particles: 10, initial_velocity: [0, 3, -4]}");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("feeding.initial_velocity has speed 5 m/s, above check.impact_speed = 1 m/s"), std::string::npos)
      << w[0];
  EXPECT_TRUE(speed_warnings("feeding: {particles: 10, initial_velocity: [0, 0, -0.5]}").empty());
  EXPECT_TRUE(speed_warnings("time: {step: 1.0e-5}\ncheck: {impact_speed: 6}\n"
                             "feeding: {particles: 10, initial_velocity: [0, 3, -4]}")
                  .empty());
}

// A step that time.allow_unstable lets through at or above the stability limit (5.95e-5 s for the default material)
// is warned about as such, not only as a step above 0.3 T_R: 1e-4 s is 1.68 times the limit. Below it, not.
TEST(Scene, AStepAboveTheLimitThatAllowUnstableAcceptsIsWarned) {
  const auto warnings = scene_warnings(parse("time: {step: 1.0e-4, allow_unstable: true}"));
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[1].find("time.step = 0.0001 s is at or above the stability limit 5.95"), std::string::npos)
      << warnings[1];
  EXPECT_NE(warnings[1].find("(1.68"), std::string::npos) << warnings[1];
  EXPECT_NE(warnings[1].find("time.allow_unstable is true"), std::string::npos) << warnings[1];
  const auto below = scene_warnings(parse("time: {step: 5.0e-5, allow_unstable: true}"));  // 0.58 T_R, below the limit
  ASSERT_EQ(below.size(), 1u);
  EXPECT_EQ(below[0].find("stability limit"), std::string::npos) << below[0];
}

// A refused step says which mode sets the limit and where a low limit comes from: a wider diameter_spread (the
// smallest spheres, named with the key) or the damping (dissipation_time = 1e-2 s puts the limit at 0.006 T_R,
// below the study's fraction itself, and the message said only that the step was too large).
TEST(Scene, ARefusedStepNamesWhatSetsTheLimit) {
  expect_error("time: {step: 1.0e-3}", "time.step",
               "the limit is 0.689");  // the paper's material: 0.69 T_R (docs/scene.md)
  expect_error("time: {step: 1.0e-3}", "time.step", "particle-particle contact's sticking tangential mode");
  expect_error("time: {step: 1.69e-5}\nparticles: {diameter_spread: 0.9}\nfeeding: {particles: 10}\n"
               "container: {side: cylinder, diameter: 0.04}",
               "time.step", "diameter 0.0002 m = particles.diameter 0.002 m x (1 - particles.diameter_spread 0.9)");
  expect_error("time: {step: 1.69e-5}\ncontact: {normal: {dissipation_time: 1.0e-2}}", "time.step",
               "which is not below the limit either: a limit under that fraction comes from the damping ratios");
  expect_error("time: {step: 1.69e-5}\ncontact: {normal: {dissipation_time: 1.0e-2}}", "time.step",
               "normal mode (damping ratio of the normal mode 98.5");
}

// A rolling-resistance length above the smallest radius is warned about (a unit slip: the paper's "0.003" is mm):
// 3e-3 m on spheres of R = 1 mm is 3 R. The paper's 3e-6 m and a length of R itself are not. The walls' value,
// when it is the particles' (their default), is not warned twice.
TEST(Scene, ARollingFrictionAboveTheRadiusIsWarned) {
  auto rolling_warnings = [](const std::string& yaml) {
    std::vector<std::string> found;
    for (const std::string& w : scene_warnings(parse(yaml)))
      if (w.find("rolling_friction") != std::string::npos) found.push_back(w);
    return found;
  };
  const auto w = rolling_warnings("particles: {material: {rolling_friction: 3.0e-3}}");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("particles.material.rolling_friction = 0.003 m is 3 times the smallest radius 0.001 m"),
            std::string::npos)
      << w[0];
  EXPECT_NE(w[0].find("3e-6 m"), std::string::npos) << w[0];
  EXPECT_TRUE(rolling_warnings("particles: {material: {rolling_friction: 3.0e-6}}").empty());
  EXPECT_TRUE(rolling_warnings("particles: {material: {rolling_friction: 1.0e-3}}").empty());
  const auto wall = rolling_warnings("particles: {material: {rolling_friction: 3.0e-6}}\n"
                                     "walls: {material: {rolling_friction: 2.0e-3}}\ncontainer: {floor: true}");
  ASSERT_EQ(wall.size(), 1u);
  EXPECT_NE(wall[0].find("walls.material.rolling_friction = 0.002 m"), std::string::npos) << wall[0];
}

TEST(Scene, OverridesEditTheTree) {
  YAML::Node root = YAML::Load("time: {step: 1.0e-5}\nparticles: {list: [{position: [0, 0, 0.01]}]}");
  apply_override(root, "time.duration=0.5");
  apply_override(root, "particles.material.sliding_friction=0.4");  // creates the missing map
  apply_override(root, "particles.list.0.velocity=[1, 0, 0]");
  const Scene s = parse_scene(root);
  EXPECT_EQ(s.duration_s, 0.5);
  EXPECT_EQ(s.system.particle_material.sliding_friction, 0.4);
  EXPECT_EQ(s.particles[0].velocity_m_s, Vec3(1, 0, 0));
  EXPECT_THROW(apply_override(root, "no_equals_sign"), SceneError);
  EXPECT_THROW(apply_override(root, "time..step=1"), SceneError);
  EXPECT_THROW(apply_override(root, "particles.list.5.radius=1"), SceneError);
  // An index into a list the scene does not have: a map with the key "0" was made, and the reader's message
  // ("particles.list: got {0: {...}}, expected a list") did not say that the list was missing.
  YAML::Node no_list = YAML::Load("time: {step: 1.0e-5}");
  try {
    apply_override(no_list, "particles.list.0.position=[0, 0, 0.01]");
    ADD_FAILURE() << "an index into a missing list was accepted";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("0 indexes the list particles.list, which the scene does not have; give "
                                         "the whole list, e.g. --set 'particles.list=[{...}]'"),
              std::string::npos)
        << e.what();
  }
  apply_override(no_list, "particles.list=[{position: [0, 0, 0.01]}]");  // the whole list is the way
  EXPECT_EQ(parse_scene(no_list).particles.size(), 1u);
  // An override to a bad value is caught by the reader with the key path.
  YAML::Node bad = YAML::Load("{}");
  apply_override(bad, "particles.material.poisson_ratio=0.7");
  EXPECT_THROW(parse_scene(bad), SceneError);
}

// The mutation audit of the input layer (docs/physics.md §13) found these refusals untested: `--set '=3'` (no key
// path: an empty path edited nothing and the run went on with the scene unchanged) and an index one past a list's
// last element (the first index that is not there; only indices well past the end were tried).
TEST(Scene, OverridesRefuseAnEmptyKeyPathAndTheIndexJustPastAListsEnd) {
  YAML::Node root = YAML::Load("time: {step: 1.0e-5}\nparticles: {list: [{position: [0, 0, 0.01]}]}");
  auto expect_refused = [&](const std::string& assignment, const std::string& also) {
    try {
      apply_override(root, assignment);
      ADD_FAILURE() << "--set '" << assignment << "' was accepted";
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("--set '" + assignment + "'"), std::string::npos) << msg;
      EXPECT_NE(msg.find(also), std::string::npos) << msg;
    }
  };
  expect_refused("=3", "expected key.path=value");
  // An empty value (an unset shell variable, `--set time.step=$DT`) was YAML's null and took the default step.
  expect_refused("time.step=", "got an empty value");
  expect_refused("time.step= ", "'time.step=null' for the key's default");
  // An empty component is refused by name, not left to the reader as an unknown key '' (found by the mutation
  // audit, tests/mutation/io.yaml, I07: without the check `time..step` became a key '' under time).
  expect_refused("time..step=1e-5", "empty component in key path 'time..step'");
  expect_refused(".time.step=1e-5", "empty component in key path '.time.step'");
  expect_refused("particles.list.1=[{position: [0, 0, 0.02]}]", "index 1 is past the end of the list");
  expect_refused("particles.list.1.radius=1e-3", "index 1 is past the end of the list");
  EXPECT_EQ(parse_scene(root).particles.size(), 1u);  // nothing was appended
  apply_override(root, "particles.list.0.radius=1e-3");  // the last element itself is there
  EXPECT_EQ(parse_scene(root).particles[0].radius_m, 1e-3);
}

// A vector key takes exactly three numbers: a fourth was not silently dropped (only two were tried).
TEST(Scene, AVectorOfFourNumbersIsRefused) {
  expect_error("particles: {list: [{position: [0, 0, 0.01, 0.02]}]}", "particles.list[0].position",
               "got [0, 0, 0.01, 0.02], expected a list of 3 finite numbers (m)");
  expect_error("gravity: [0, 0, -9.81, 0]", "gravity", "expected a list of 3 finite numbers (m/s^2)");
}

// docs/scene.md: container.diameter > the largest particle diameter, strictly: a cylinder exactly as wide as the
// largest sphere (2 mm, the default particles.diameter; and 2 mm of an explicit particle's radius 1 mm) is refused.
TEST(Scene, ACylinderExactlyAsWideAsTheLargestParticleIsRefused) {
  expect_error("container: {side: cylinder, diameter: 0.002}", "container.diameter",
               "got 0.002 m, expected a diameter larger than the largest particle (0.002 m)");
  expect_error("particles: {diameter: 0.001, list: [{position: [0, 0, 0.01], radius: 0.001}]}\n"
               "container: {side: cylinder, diameter: 0.002}",
               "container.diameter", "larger than the largest particle (0.002 m)");
  EXPECT_NO_THROW(parse("container: {side: cylinder, diameter: 0.0021}"));
}

// A feeding map without feeding.particles or feeding.fill_height (deleted, or misspelt and nulled) made a plain
// run: `dem run` wrote 0 particles after 0 steps with exit 0, every feeding key unused. Refused, naming the first
// such key, its value and the two keys that were expected; an empty or null feeding map is still no feeding.
TEST(Scene, FeedingKeysWithoutAnAmountAreRefused) {
  const std::string silo = "container: {side: cylinder, diameter: 0.02}\n";
  expect_error(silo + "feeding: {batches: 10}", "feeding.batches", "feeding.particles or feeding.fill_height");
  expect_error(silo + "feeding: {batch_size: 100}", "feeding.batch_size", "got '100'");
  expect_error(silo + "feeding: {settle: {max_time: 0.5}}", "feeding.settle", "feeding.particles or feeding.fill_height");
  expect_error(silo + "feeding: {particles: null, insertion_gap: 0.004}", "feeding.insertion_gap", "plain run");
  EXPECT_FALSE(parse(silo + "feeding: {}").feeding.enabled);
  EXPECT_FALSE(parse(silo + "feeding:").feeding.enabled);
  EXPECT_FALSE(parse(silo + "feeding: {particles: null, batches: null}").feeding.enabled);
  EXPECT_TRUE(parse(silo + "feeding: {particles: 100, batches: 10}").feeding.enabled);
}

// contact.normal.restitution is the restitution law's e, dissipation_time and damping_prefactor the viscoelastic
// law's A and p. Set on the other law they were read and ignored: `restitution: 0.1` on the study's (viscoelastic)
// scene ran exactly the scene without it. Refused, naming the key, its value, the law in use and the law it
// belongs to. The default itself is accepted, since every resolved scene lists all three keys.
TEST(Scene, NormalLawKeysOfTheOtherLawAreRefused) {
  expect_error("contact: {normal: {restitution: 0.1}}", "contact.normal.restitution", "got '0.1'");
  expect_error("contact: {normal: {model: viscoelastic, restitution: 0.99}}", "contact.normal.restitution",
               "contact.normal.model: restitution");
  expect_error("contact: {normal: {model: restitution, dissipation_time: 0}}", "contact.normal.dissipation_time",
               "viscoelastic law only");
  expect_error("contact: {normal: {model: restitution, damping_prefactor: 1}}", "contact.normal.damping_prefactor",
               "with contact.normal.model restitution");
  // Each key with its own law, and the other law's keys at their defaults, are accepted.
  EXPECT_EQ(parse("contact: {normal: {model: restitution, restitution: 0.1}}").system.contact.restitution, 0.1);
  EXPECT_EQ(parse("contact: {normal: {dissipation_time: 0, damping_prefactor: 1.5, restitution: 0.7}}")
                .system.contact.dissipation_time_s, 0.0);
  // The resolved scene of either law reads back (it writes every key, the other law's at its default).
  for (const char* normal : {"{model: restitution, restitution: 0.2}", "{model: viscoelastic, dissipation_time: 1.0e-5}"}) {
    const std::string yaml = scene_to_yaml(parse(std::string("contact: {normal: ") + normal + "}"));
    EXPECT_EQ(scene_to_yaml(parse_scene(YAML::Load(yaml))), yaml) << normal;
  }
}

// Keys that only matter under a model the scene switches off were read and ignored: rolling_friction with
// contact.rolling.model none (a sweep of mu_r under none ran one scene several times, and the run file recorded
// the default 3e-6 m for a run with no rolling resistance), damping_prefactor with dissipation_time 0 (p
// multiplies A), the tangential damping ratio and lever arm with no sliding friction anywhere (no tangential
// force). Each is refused naming the key, its value and the setting that switches it off (docs/scene.md).
TEST(Scene, KeysOfAModelThatIsOffAreRefused) {
  expect_error("particles: {material: {rolling_friction: 6.0e-6}}\ncontact: {rolling: {model: none}}",
               "particles.material.rolling_friction", "got '6.0e-6' m, expected 0 with contact.rolling.model none");
  // The default length too: under none the key's default is 0, and 3e-6 given explicitly is ignored like any other.
  expect_error("particles: {material: {rolling_friction: 3.0e-6}}\ncontact: {rolling: {model: none}}",
               "particles.material.rolling_friction", "own_omega or relative_omega");
  expect_error("particles: {material: {rolling_friction: 0}}\nwalls: {material: {rolling_friction: 1.0e-5}}\n"
               "contact: {rolling: {model: none}}",
               "walls.material.rolling_friction", "got '1.0e-5' m");
  // An override that switches the model off meets the file's length (the study's scenes give 3e-6 m).
  {
    YAML::Node root = YAML::Load("particles: {material: {rolling_friction: 3.0e-6}}\ncontact: {rolling: {model: own_omega}}");
    apply_override(root, "contact.rolling.model=none");
    try {
      (void)parse_scene(root);
      ADD_FAILURE() << "rolling_friction under an overridden model none accepted";
    } catch (const SceneError& e) {
      EXPECT_NE(std::string(e.what()).find("'particles.material.rolling_friction'"), std::string::npos) << e.what();
    }
  }
  expect_error("contact: {normal: {dissipation_time: 0, damping_prefactor: 1}}", "contact.normal.damping_prefactor",
               "with contact.normal.dissipation_time 0");
  const std::string frictionless =
      "particles: {material: {sliding_friction: 0}}\nwalls: {material: {sliding_friction: 0}}\n";
  expect_error(frictionless + "contact: {tangential: {damping_ratio: 0.2}}", "contact.tangential.damping_ratio",
               "got '0.2', expected a damping_ratio of 0 with particles.material.sliding_friction and "
               "walls.material.sliding_friction both 0");
  expect_error(frictionless + "contact: {tangential: {lever_arm: radius_minus_half_overlap}}",
               "contact.tangential.lever_arm", "got 'radius_minus_half_overlap', expected lever_arm radius");
  // The walls default to the particle material: frictionless particles alone switch the tangential force off.
  expect_error("particles: {material: {sliding_friction: 0}}\ncontact: {tangential: {damping_ratio: 0.2}}",
               "contact.tangential.damping_ratio", "both 0");

  // The plain run's keys in a feeding scene: a feeding run lasts until its last batch and writes no snapshots.
  const std::string feeding = "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10}\n";
  expect_error(feeding + "time: {duration: 1.0}", "time.duration", "got 1 s, expected 0 in a feeding scene");
  expect_error(feeding + "output: {sample_interval: 0.01}", "output.sample_interval", "got 0.01 s, expected 0");
  expect_error(feeding + "output: {sample_times: [0, 0.5]}", "output.sample_times",
               "got [0, 0.5] s, expected [] (no times) in a feeding scene");
  EXPECT_EQ(parse(feeding + "time: {duration: 0}\noutput: {sample_interval: 0, sample_times: []}").duration_s, 0.0);
  EXPECT_EQ(parse("time: {duration: 1.0}\noutput: {sample_times: [0, 0.5]}").output.sample_times_s.size(), 2u);

  // Accepted: the value the switched-off model has, and each key where its model is on.
  const Scene none = parse("contact: {rolling: {model: none}}");
  EXPECT_EQ(none.system.particle_material.rolling_friction_m, 0.0);  // not the 3e-6 m of the other models
  EXPECT_EQ(none.system.wall_material.rolling_friction_m, 0.0);
  EXPECT_EQ(parse("particles: {material: {rolling_friction: 0}}\nwalls: {material: {rolling_friction: 0}}\n"
                  "contact: {rolling: {model: none}}").system.wall_material.rolling_friction_m, 0.0);
  EXPECT_EQ(parse("particles: {material: {rolling_friction: 6.0e-6}}\ncontact: {rolling: {model: relative_omega}}")
                .system.particle_material.rolling_friction_m, 6e-6);
  EXPECT_EQ(parse("contact: {normal: {dissipation_time: 1.0e-5, damping_prefactor: 1}}").system.contact.damping_prefactor, 1.0);
  // Friction on the walls alone gives wall contacts a tangential force: the keys matter there.
  EXPECT_EQ(parse("particles: {material: {sliding_friction: 0}}\nwalls: {material: {sliding_friction: 0.3}}\n"
                  "contact: {tangential: {damping_ratio: 0.2}}").system.contact.tangential_damping_ratio, 0.2);
  EXPECT_EQ(parse(frictionless + "contact: {tangential: {damping_ratio: 0, lever_arm: radius}}").system.contact.lever_arm,
            "radius");
  // The resolved scene of each reads back to itself (it writes every key: rolling_friction 0 under none).
  for (const std::string& yaml :
       {std::string("contact: {rolling: {model: none}}"), std::string("contact: {normal: {dissipation_time: 0}}"),
        frictionless, feeding}) {
    const std::string resolved = scene_to_yaml(parse(yaml));
    EXPECT_EQ(scene_to_yaml(parse_scene(YAML::Load(resolved))), resolved) << yaml;
  }
}

// The walls are the floor and the cylinder (boundary/walls.hpp); periodic sides are none. Without either no particle
// touches a wall, and walls.material was read and ignored by the run (it entered only the stability limit's
// particle-wall mode and the run file). Each of its keys is refused there at another value than its default, the
// particle material's, naming the key, its value, that default and the container; with a floor or a cylinder, or
// at the particle material's value (as the resolved scene writes it), it is accepted.
TEST(Scene, WallMaterialWithoutWallsIsRefused) {
  const std::string open = "container: {floor: false}\ngravity: [0, 0, 0]\n";
  const std::string box = "container: {floor: false, side: periodic, box: [0.01, 0.01]}\ngravity: [0, 0, 0]\n";
  expect_error(open + "walls: {material: {sliding_friction: 0.5}}", "walls.material.sliding_friction",
               "got '0.5', expected the particle material's 0.3 (its default) in a scene without walls "
               "(container.floor is false and container.side is none)");
  expect_error(box + "walls: {material: {youngs_modulus: 1.0e9}}", "walls.material.youngs_modulus",
               "got '1.0e9' Pa, expected the particle material's 10000000 Pa (its default)");
  expect_error(box + "walls: {material: {poisson_ratio: 0.2}}", "walls.material.poisson_ratio",
               "container.side is periodic (periodic sides are no walls)");
  expect_error(open + "walls: {material: {rolling_friction: 1.0e-5}}", "walls.material.rolling_friction",
               "got '1.0e-5' m, expected the particle material's 3e-06 m");
  // The default is the particle material's, whatever that is: a wall key following a changed particle key is not.
  expect_error(open + "particles: {material: {sliding_friction: 0.5}}\nwalls: {material: {sliding_friction: 0.3}}",
               "walls.material.sliding_friction", "got '0.3', expected the particle material's 0.5");
  // Accepted: the particle material's values given again, and any wall material where a wall is.
  EXPECT_EQ(parse(open + "particles: {material: {sliding_friction: 0.5}}\nwalls: {material: {sliding_friction: 0.5, "
                         "youngs_modulus: 1.0e7}}").system.wall_material.sliding_friction, 0.5);
  EXPECT_EQ(parse(box + "walls: {material: {}}").system.wall_material.youngs_modulus_Pa, 1e7);
  for (const std::string& walled : {std::string("container: {floor: true, side: periodic, box: [0.01, 0.01]}\n"),
                                    std::string("container: {floor: false, side: cylinder, diameter: 0.02}\ngravity: [0, 0, 0]\n"),
                                    std::string("container: {floor: true}\n")})
    EXPECT_EQ(parse(walled + "walls: {material: {sliding_friction: 0.5, youngs_modulus: 1.0e9}}")
                  .system.wall_material.youngs_modulus_Pa, 1e9) << walled;
  // A scene without walls reads back from its resolved scene, which lists walls.material (the particles').
  const std::string resolved = scene_to_yaml(parse(open + "particles: {material: {sliding_friction: 0.5}}"));
  EXPECT_EQ(scene_to_yaml(parse_scene(YAML::Load(resolved))), resolved);
}

// The converse of the plain run's keys in a feeding scene: the seed draws only the fed particles, and
// particles.diameter_spread is the spread of their diameters. A plain run (no feeding.particles, no
// feeding.fill_height) read both and ignored them: runs under distinct seeds were one run; a spread only lowered
// the stability limit and widened the container's checks for spheres it never has. Refused at any value but their
// defaults (1 and 0), naming the key, the value and why; accepted where a scene feeds; a misspelt feeding map is
// an unknown key, not a plain run's seed.
TEST(Scene, KeysOnlyTheFeedingReads) {
  expect_error("seed: 7", "seed", "got 7, expected 1 (its default) in a plain run (no feeding.particles or "
               "feeding.fill_height");
  expect_error("seed: 2\ntime: {duration: 0.01}\nparticles: {list: [{position: [0, 0, 0.01]}]}", "seed",
               "runs under distinct seeds would be the same run");
  expect_error("particles: {diameter_spread: 0.3}", "particles.diameter_spread",
               "got 0.3, expected 0 (its default) in a plain run");
  expect_error("seed: 7\nfeedng: {particles: 10}", "feedng", "unknown key");
  EXPECT_EQ(parse("seed: 1\nparticles: {diameter_spread: 0}").seed, 1u);
  const std::string feeding = "container: {side: cylinder, diameter: 0.04}\nfeeding: {particles: 10}\n";
  const Scene fed = parse(feeding + "seed: 7\nparticles: {diameter_spread: 0.3}");
  EXPECT_EQ(fed.seed, 7u);
  EXPECT_EQ(fed.diameter_spread, 0.3);
  const Scene by_height = parse("container: {side: cylinder, diameter: 0.04}\nfeeding: {fill_height: 0.01, "
                                "batch_size: 10}\nseed: 9\nparticles: {diameter_spread: 0.2}");
  EXPECT_EQ(by_height.seed, 9u);
  // The resolved scene of a plain run writes seed 1 and spread 0: it reads back.
  const std::string resolved = scene_to_yaml(parse("time: {duration: 0.01}"));
  EXPECT_EQ(scene_to_yaml(parse_scene(YAML::Load(resolved))), resolved);
}

// An unknown key said only "unknown key (see docs/scene.md)". The message now gives the value, the keys that map
// takes, and the nearest of them for a misspelling (not for a key unlike any of them).
TEST(Scene, UnknownKeyListsTheKeysOfItsMap) {
  expect_error("feeding: {particles: 10, settle: {kinetc_energy: 1.0e-3}}", "feeding.settle.kinetc_energy",
               "got '1.0e-3', unknown key; expected one of: check_interval, force_tolerance, kinetic_energy, max_time, "
               "min_time, window (did you mean 'kinetic_energy'?)");
  expect_error("measure: {slab_heigth: 0.006}", "measure.slab_heigth", "expected one of: slab_height (did you mean 'slab_height'?)");
  try {
    parse("colour: blue");
    ADD_FAILURE() << "colour accepted";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("expected one of: check, contact, container, feeding, gravity, measure, neighbor, output, "
                       "particles, seed, time, walls"),
              std::string::npos) << msg;
    EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;  // no key is near "colour"
  }
}

// The resolved scene written to run files reads back to the same scene.
TEST(Scene, ResolvedYamlRoundTrips) {
  const Scene a = parse(R"(
time: {step: 1.0e-6}
container: {side: periodic, box: [0.02, 0.03]}
particles: {list: [{position: [0, 0, 0.01], angular_velocity: [1, 2, 3]}]}
feeding: {particles: 10, batches: 2, settle: {max_time: 0.1}}
)");
  const std::string yaml = scene_to_yaml(a);
  const Scene b = parse_scene(YAML::Load(yaml));
  EXPECT_EQ(scene_to_yaml(b), yaml);
  EXPECT_EQ(b.system.container.period_m, Vec3(0.02, 0.03, 0));
  EXPECT_EQ(b.particles[0].angular_velocity_rad_s, Vec3(1, 2, 3));
  EXPECT_EQ(b.feeding.total_particles, 10);
  EXPECT_EQ(b.feeding.settle.max_time_s, 0.1);
  // The plain run's keys (a feeding scene refuses them at other values than their defaults).
  const std::string plain = scene_to_yaml(parse(R"(
time: {step: 1.0e-6, duration: 0.002}
particles: {list: [{position: [0, 0, 0.01]}]}
output: {sample_interval: 0.001, sample_times: [0.0005]}
)"));
  const Scene c = parse_scene(YAML::Load(plain));
  EXPECT_EQ(scene_to_yaml(c), plain);
  EXPECT_EQ(c.duration_s, 0.002);
  EXPECT_EQ(c.output.sample_interval_s, 0.001);
}

// contact.tangential.lever_arm came after runs had been stored: a default scene's resolved YAML leaves it out, so
// that resuming a run (or its checkpoint) written before the key is not refused as a changed scene ("(absent) ->
// radius") and the pipeline's --restart-if-changed does not rerun it; the other value is written and read back.
TEST(Scene, DefaultLeverArmIsLeftOutOfTheResolvedSceneAndTheOtherRoundTrips) {
  const std::string base = R"(
container: {side: cylinder, diameter: 0.04}
particles: {list: [{position: [0, 0, 0.01]}]}
feeding: {particles: 10, batches: 2}
)";
  const std::string plain = scene_to_yaml(parse(base));
  EXPECT_EQ(plain.find("lever_arm"), std::string::npos) << plain;
  EXPECT_TRUE(scene_changes(plain, scene_to_yaml(parse(base + "contact: {tangential: {lever_arm: radius}}\n"))).empty());
  const std::string half = scene_to_yaml(parse(base + "contact: {tangential: {lever_arm: radius_minus_half_overlap}}\n"));
  EXPECT_NE(half.find("lever_arm: radius_minus_half_overlap"), std::string::npos) << half;
  EXPECT_EQ(parse_scene(YAML::Load(half)).system.contact.lever_arm, kLeverArmHalfOverlap);
  const std::vector<SceneChange> c = scene_changes(plain, half);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].key, "contact.tangential.lever_arm");
}

// What a resume compares (protocol/feeding.cpp): the changed keys of two resolved scenes, in the scene's order,
// each with both values in their shortest form; a key only one has is "(absent)" in the other.
TEST(Scene, ChangesNameEachDifferingKeyWithBothValues) {
  const std::string a = scene_to_yaml(parse(R"(
container: {side: cylinder, diameter: 0.04}
particles: {list: [{position: [0, 0, 0.01]}, {position: [0, 0, 0.02]}]}
feeding: {particles: 10, batches: 2}
)"));
  EXPECT_TRUE(scene_changes(a, a).empty());
  const std::string b = scene_to_yaml(parse(R"(
seed: 3
container: {side: cylinder, diameter: 0.04}
particles: {material: {sliding_friction: 0.6}, list: [{position: [0, 0, 0.01]}, {position: [0, 0.001, 0.02]}]}
feeding: {particles: 10, batch_size: 5}
)"));
  const std::vector<SceneChange> c = scene_changes(a, b);
  ASSERT_EQ(c.size(), 6u);
  auto expect = [&](std::size_t k, const std::string& key, const std::string& old_value, const std::string& new_value) {
    EXPECT_EQ(c[k].key, key);
    EXPECT_EQ(c[k].old_value, old_value) << key;
    EXPECT_EQ(c[k].new_value, new_value) << key;
  };
  expect(0, "seed", "1", "3");
  expect(1, "particles.material.sliding_friction", "0.3", "0.6");
  expect(2, "particles.list[1].position", "[0, 0, 0.02]", "[0, 0.001, 0.02]");
  expect(3, "walls.material.sliding_friction", "0.3", "0.6");  // the wall material defaults to the particles'
  expect(4, "feeding.batches", "2", "(absent)");
  expect(5, "feeding.batch_size", "(absent)", "5");
  // Only these keys may differ between a checkpoint's scene and its resume (docs/run-file.md, "The checkpoint").
  for (const std::string key : {"output.sample_interval", "output.sample_times", "time.duration",
                                "time.allow_unstable", "check.impact_speed", "measure.slab_height"})
    EXPECT_FALSE(affects_feeding_state(key)) << key;
  for (const std::string key : {"seed", "time.step", "neighbor.skin", "feeding.settle.max_time", "particles.list[0].radius"})
    EXPECT_TRUE(affects_feeding_state(key)) << key;
}

// docs/scene.md documents every key: every key of a resolved scene (scene_to_yaml writes them all, feeding
// included) appears in the page, either as its full dotted path or as its own name in the table of its
// parent (materials, list elements).
TEST(Scene, EveryKeyIsDocumented) {
  std::ifstream in(std::string(JANSSEN_SOURCE_DIR) + "/docs/scene.md");
  ASSERT_TRUE(in) << "docs/scene.md missing";
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  auto documented = [&](const std::string& s) { return doc.find("`" + s + "`") != std::string::npos; };
  const Scene full = parse(R"(
container: {side: cylinder, diameter: 0.04}
particles: {list: [{position: [0, 0, 0.01]}]}
feeding: {particles: 10}
)");
  int keys = 0;
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n, const std::string& path) {
    if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        const std::string child = path.empty() ? key : path + "." + key;
        ++keys;
        EXPECT_TRUE(documented(child) || (documented(key) && documented(path))) << child << " is not in docs/scene.md";
        walk(kv.second, child);
      }
    } else if (n.IsSequence()) {
      for (const auto& e : n) if (e.IsMap()) walk(e, path);
    }
  };
  walk(YAML::Load(scene_to_yaml(full)), "");
  EXPECT_GT(keys, 50);
}

// ---------------------------------------------------------------- docs/scene.md's tables against the reader

std::string scene_doc() {
  std::ifstream in(std::string(JANSSEN_SOURCE_DIR) + "/docs/scene.md");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(' ');
  const auto b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// One row of a key table of docs/scene.md: the key's paths as --set writes them (a material key under both
// materials, a list element's key under particles.list.0) and its default and allowed cells as written.
struct DocRow {
  std::vector<std::string> paths;
  std::string default_cell, allowed_cell;
};

std::vector<DocRow> scene_doc_rows() {
  std::vector<DocRow> rows;
  enum class Section { Plain, Materials, ListElement } section = Section::Plain;
  std::stringstream lines(scene_doc());
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("## ", 0) == 0) section = line == "## Materials" ? Section::Materials : Section::Plain;
    if (line.rfind("Keys of each element of `particles.list`", 0) == 0) section = Section::ListElement;
    if (line.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream cs(line.substr(1));
    for (std::string c; std::getline(cs, c, '|');) cells.push_back(trim(c));
    if (cells.size() < 6) continue;  // not a key table (key, type, unit, default, allowed, meaning)
    const std::string key = cells[0].substr(1, cells[0].size() - 2);
    DocRow row{{}, cells[3], cells[4]};
    if (section == Section::Materials) row.paths = {"particles.material." + key, "walls.material." + key};
    else if (section == Section::ListElement) row.paths = {"particles.list.0." + key};
    else row.paths = {key};
    rows.push_back(row);
  }
  return rows;
}

// The key path as the reader's messages write it: particles.list[0].radius for particles.list.0.radius.
std::string message_path(const std::string& path) { return std::regex_replace(path, std::regex(R"(\.(\d+)\.)"), "[$1]."); }

// The node at a dotted path of a resolved scene (a numeric component indexes a list); undefined if absent.
YAML::Node node_at(const YAML::Node& root, const std::string& path) {
  YAML::Node cur = YAML::Clone(root);
  std::stringstream ss(path);
  for (std::string part; std::getline(ss, part, '.');) {
    if (cur.IsSequence()) cur = cur[std::stoul(part)];
    else if (cur.IsMap() && cur[part]) cur = cur[part];
    else return YAML::Node(YAML::NodeType::Undefined);
  }
  return cur;
}

// Scenes the documented defaults and ranges are tried on, one per way of feeding (and the periodic box, for
// container.period_z): a key is tried on the first whose resolved scene has it.
const std::vector<std::string> kDocBases = {
    "container: {side: cylinder, diameter: 0.04}\nparticles: {list: [{position: [0, 0, 0.01]}]}\n"
    "feeding: {particles: 10000000}\n",
    "container: {side: cylinder, diameter: 0.04}\nfeeding: {particles: 100, batch_size: 10}\n",
    "container: {side: cylinder, diameter: 0.04}\nfeeding: {fill_height: 0.05, batch_size: 10}\n",
    "container: {side: periodic, box: [0.02, 0.02]}\nfeeding: {particles: 100}\n",
};

std::optional<std::string> base_with(const std::string& path) {
  for (const std::string& base : kDocBases)
    if (node_at(YAML::Load(scene_to_yaml(parse(base))), path).IsDefined()) return base;
  return std::nullopt;
}

// For a default: the first of the empty scene and the bases that leaves the key out but resolves it.
std::optional<std::string> base_without(const std::string& path) {
  std::vector<std::string> bases = {"{}"};
  bases.insert(bases.end(), kDocBases.begin(), kDocBases.end());
  for (const std::string& base : bases)
    if (!node_at(YAML::Load(base), path).IsDefined() && node_at(YAML::Load(scene_to_yaml(parse(base))), path).IsDefined())
      return base;
  return std::nullopt;
}

// The reader's verdict on a base scene with overrides: empty if accepted, else its message.
std::optional<std::string> refusal(const std::string& base, const std::vector<std::string>& overrides) {
  YAML::Node root = YAML::Load(base);
  try {
    for (const std::string& o : overrides) apply_override(root, o);
    parse_scene(root);
    return std::nullopt;
  } catch (const SceneError& e) {
    return std::string(e.what());
  }
}

std::string doc_number_text(std::string text) {
  text = std::regex_replace(text, std::regex("\u2212"), "-");  // the page's minus sign
  text.erase(std::remove(text.begin(), text.end(), ' '), text.end());  // 10 000 000
  return text == "2^53" ? "9007199254740992" : text;
}
double doc_number(const std::string& text) { return std::stod(doc_number_text(text)); }
long long doc_integer(const std::string& text) { return std::stoll(doc_number_text(text)); }

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Every default that docs/scene.md writes as a value (a number, vector, name or boolean, or a multiple of
// particles.diameter) is the value the reader fills in: the resolved scene of a scene without the key.
TEST(Scene, DocumentedDefaultsAreTheReadersDefaults) {
  const double d = parse("{}").particle_diameter_m;
  const std::regex literal("^`([^`]+)`$");
  const std::regex of_diameter(R"(^`(\d+(?:\.\d+)?) × particles\.diameter`$)");
  int checked = 0;
  for (const DocRow& row : scene_doc_rows()) {
    std::smatch m;
    for (const std::string& path : row.paths) {
      if (path == "contact.tangential.lever_arm") {  // the one key a default scene does not write (see above)
        ASSERT_TRUE(std::regex_match(row.default_cell, m, literal)) << path;
        EXPECT_EQ(parse("{}").system.contact.lever_arm, m[1].str()) << path << ": docs/scene.md says " << row.default_cell;
        ++checked;
        continue;
      }
      const std::optional<std::string> base = base_without(path);
      if (!std::regex_match(row.default_cell, m, literal)) continue;  // *required*, absent, the particle material
      ASSERT_TRUE(base) << path << " has a documented default but is in no resolved scene";
      const YAML::Node got = node_at(YAML::Load(scene_to_yaml(parse(*base))), path);
      ++checked;
      std::smatch k;
      if (std::regex_match(row.default_cell, k, of_diameter)) {
        EXPECT_DOUBLE_EQ(got.as<double>(), std::stod(k[1]) * d) << path << ": docs/scene.md says " << row.default_cell;
        continue;
      }
      if (row.default_cell == "`particles.diameter / 2`") {
        EXPECT_DOUBLE_EQ(got.as<double>(), d / 2) << path;
        continue;
      }
      const YAML::Node want = YAML::Load(m[1].str());
      if (want.IsSequence()) {
        ASSERT_TRUE(got.IsSequence()) << path;
        ASSERT_EQ(got.size(), want.size()) << path;
        for (std::size_t i = 0; i < want.size(); ++i)
          EXPECT_EQ(got[i].as<double>(), want[i].as<double>()) << path << ": docs/scene.md says " << row.default_cell;
        continue;
      }
      double want_number = 0;
      if (YAML::convert<double>::decode(want, want_number) && want.as<std::string>() != "true" &&
          want.as<std::string>() != "false")
        EXPECT_EQ(got.as<double>(), want_number) << path << ": docs/scene.md says " << row.default_cell;
      else
        EXPECT_EQ(got.as<std::string>(), want.as<std::string>()) << path << ": docs/scene.md says " << row.default_cell;
    }
  }
  EXPECT_GE(checked, 45);  // the tables hold about 50 such defaults: the pattern still finds them
}

// Every allowed range that docs/scene.md writes as a bound (> 0, ≥ 0, an interval, a range of integers, a list of
// names) is the reader's: a value just outside is refused with the key named, and a closed bound is accepted
// (time.allow_unstable set, so that a bound that moves the stability limit is judged on its own key).
TEST(Scene, DocumentedRangesAreTheReadersRanges) {
  const std::regex above(R"(^(each )?(>|≥) (0)(?:$|[,;].*))");
  const std::regex interval(R"(^([\[(])([−\d.]+), ([−\d.]+)([\])])(?:$|[,;].*))");
  const std::regex integers(R"(^(\d[\d ]*|2\^53) … (\d[\d ]*\d|2\^53)(?:$|[,;].*))");
  const std::regex names(R"(^`[a-z_]+`(?:, `[a-z_]+`)*$)");
  int checked = 0;
  for (const DocRow& row : scene_doc_rows()) {
    for (const std::string& path : row.paths) {
      // The plain run's keys (time.duration, output.*) are refused in a feeding scene at any value but their
      // defaults (KeysOfAModelThatIsOffAreRefused): their ranges are tried on a plain run.
      const bool plain = path == "time.duration" || path.rfind("output.", 0) == 0;
      const std::optional<std::string> base = plain ? std::optional<std::string>("{}") : base_with(path);
      if (!base) continue;
      const std::string cell = row.allowed_cell;
      // contact.normal.restitution is the restitution law's parameter, refused at another value than its default
      // under the default viscoelastic law (NormalLawKeysOfTheOtherLawAreRefused): its range is tried with its law.
      const std::string law = path == "contact.normal.restitution" ? "contact.normal.model=restitution"
                                                                   : "contact.normal.model=viscoelastic";
      auto with = [&](const std::string& value) {
        return refusal(*base, {"time.allow_unstable=true", law, path + "=" + value});
      };
      auto expect_refused = [&](const std::string& value) {
        const std::optional<std::string> r = with(value);
        ASSERT_TRUE(r) << path << " = " << value << " accepted; docs/scene.md allows " << cell;
        EXPECT_TRUE(r->find("'" + message_path(path) + "'") != std::string::npos ||
                    r->find("'" + message_path(path) + "[") != std::string::npos)
            << path << " = " << value << ": " << *r;
      };
      auto expect_accepted = [&](const std::string& value) {
        const std::optional<std::string> r = with(value);
        EXPECT_FALSE(r) << path << " = " << value << " refused; docs/scene.md allows " << cell << ": " << r.value_or("");
      };
      std::smatch m;
      if (std::regex_match(cell, m, above)) {
        const bool list = m[1].matched;
        auto v = [&](const std::string& x) { return list ? "[" + x + "]" : x; };
        expect_refused(v(m[2] == ">" ? "0" : "-1e-9"));
        if (m[2] == "≥") expect_accepted(v("0"));
      } else if (std::regex_match(cell, m, interval)) {
        const double lo = doc_number(m[2]), hi = doc_number(m[3]), eps = 1e-6 * (hi - lo);
        if (m[1] == "(") expect_refused(number_text(lo));
        else { expect_accepted(number_text(lo)); expect_refused(number_text(lo - eps)); }
        if (m[4] == ")") expect_refused(number_text(hi));
        else { expect_accepted(number_text(hi)); expect_refused(number_text(hi + eps)); }
      } else if (std::regex_match(cell, m, integers)) {
        const long long lo = doc_integer(m[1]), hi = doc_integer(m[2]);
        expect_accepted(std::to_string(lo));
        expect_accepted(std::to_string(hi));
        expect_refused(std::to_string(lo - 1));
        expect_refused(std::to_string(hi + 1));
      } else if (std::regex_match(cell, names)) {
        // The names the reader lists when it refuses another are the documented ones, in any order.
        std::set<std::string> documented;
        const std::regex name("`([a-z_]+)`");
        for (std::sregex_iterator it(cell.begin(), cell.end(), name), end; it != end; ++it)
          documented.insert((*it)[1]);
        const std::optional<std::string> r = with("no_such_name");
        ASSERT_TRUE(r) << path;
        const auto at = r->find("expected one of: ");
        ASSERT_NE(at, std::string::npos) << *r;
        std::set<std::string> listed;
        std::stringstream ls(r->substr(at + 17));
        for (std::string n; std::getline(ls, n, ',');) listed.insert(trim(n));
        EXPECT_EQ(listed, documented) << path << ": the reader says " << *r;
      } else {
        continue;  // a bound in words (inside the container, finite, > 2 (d_max + skin)): tested on its own
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 35);  // the tables hold about 40 such ranges: the patterns still find them
}

// The example scenes of docs/scene.md are accepted as written.
TEST(Scene, DocumentedExamplesAreValid) {
  const std::string doc = scene_doc();
  const std::regex block("```yaml\n([^`]*)```");
  int examples = 0;
  for (std::sregex_iterator it(doc.begin(), doc.end(), block), end; it != end; ++it, ++examples)
    EXPECT_NO_THROW(parse((*it)[1])) << (*it)[1];
  EXPECT_GE(examples, 2);
}

}  // namespace
}  // namespace dem
