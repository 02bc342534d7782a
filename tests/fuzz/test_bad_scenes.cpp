// A table of hand-written bad scenes (issue 7): each is refused with an error that names the key (or the file
// problem) and says what was expected. The expected words are written from the scene reference
// (docs/scene.md), not copied from the program's output.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "scene/scene.hpp"

namespace {

struct BadScene {
  const char* name;
  std::string text;
  std::vector<std::string> expected;  // every one must appear in the message
};

void PrintTo(const BadScene& b, std::ostream* os) { *os << b.name; }

class BadScenes : public ::testing::TestWithParam<BadScene> {};

TEST_P(BadScenes, AreRefusedNamingTheKeyAndWhatWasExpected) {
  const BadScene& bad = GetParam();
  const auto path = std::filesystem::temp_directory_path() /
                    ("bad-scene-" + std::string(bad.name) + "-" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(path, std::ios::binary);
    out << bad.text;
  }
  try {
    (void)dem::load_scene(path.string());
    ADD_FAILURE() << bad.name << ": accepted";
  } catch (const dem::SceneError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    for (const std::string& word : bad.expected) EXPECT_NE(message.find(word), std::string::npos) << message;
  }
  std::filesystem::remove(path);
}

// Binary garbage with embedded NULs: the length is the literal's size less its terminator (a hand-counted
// length read past the literal's end; AddressSanitizer found it).
constexpr char kBinaryBytes[] = "\x00\x01\xff\xfe\x89PNG\r\n\x1a\n\x00\x00garbage";
const std::string kBinary(kBinaryBytes, sizeof kBinaryBytes - 1);

INSTANTIATE_TEST_SUITE_P(
    Table, BadScenes,
    ::testing::Values(
        BadScene{"wrong_type", "particles: {density: heavy}\n", {"particles.density", "a number > 0"}},
        BadScene{"negative", "particles: {density: -2500}\n", {"particles.density", "-2500", "> 0"}},
        BadScene{"zero_step", "time: {step: 0}\n", {"time.step", "> 0"}},
        BadScene{"nan", "particles: {density: .nan}\n", {"particles.density", "finite"}},
        BadScene{"infinity", "particles: {material: {youngs_modulus: .inf}}\n",
                 {"particles.material.youngs_modulus", "finite"}},
        BadScene{"poisson_out_of_range", "particles: {material: {poisson_ratio: 0.5}}\n",
                 {"particles.material.poisson_ratio", "(-1, 0.5)"}},
        BadScene{"negative_friction", "walls: {material: {sliding_friction: -0.1}}\n",
                 {"walls.material.sliding_friction", ">= 0"}},
        BadScene{"container_smaller_than_a_particle", "container: {side: cylinder, diameter: 0.0015}\n",
                 {"container.diameter", "got 0.0015 m", "larger than the largest particle"}},
        BadScene{"periodic_box_too_small", "container: {side: periodic, box: [0.003, 0.04]}\n",
                 {"'container.box[0]'", "got 0.003 m", "larger than"}},
        // A user changing the periodic box (docs/scene.md: container.box, two numbers > 2 (d_max + skin)).
        BadScene{"periodic_box_side_zero", "container: {side: periodic, box: [0, 0.04]}\n",
                 {"'container.box[0]'", "got '0'", "> 0"}},
        BadScene{"periodic_box_side_negative", "container: {side: periodic, box: [0.04, -0.04]}\n",
                 {"'container.box[1]'", "-0.04", "> 0"}},
        BadScene{"periodic_box_side_not_a_number", "container: {side: periodic, box: [wide, 0.04]}\n",
                 {"'container.box[0]'", "wide", "> 0"}},
        // .inf is > 0: the message said "expected a number > 0"; it must say finite.
        BadScene{"periodic_box_side_inf", "container: {side: periodic, box: [0.04, .inf]}\n",
                 {"'container.box[1]'", ".inf", "finite"}},
        BadScene{"periodic_box_one_number", "container: {side: periodic, box: 0.04}\n",
                 {"'container.box'", "0.04", "a list of numbers"}},
        BadScene{"periodic_box_three_sides", "container: {side: periodic, box: [0.04, 0.04, 0.04]}\n",
                 {"'container.box'", "3 values", "two box sides"}},
        BadScene{"periodic_box_missing", "container: {side: periodic}\n", {"'container.box'", "two box sides"}},
        // A cylinder's key in a periodic scene is refused as such, whatever its value (a non-number was told to
        // be a number > 0).
        BadScene{"periodic_with_a_cylinder_diameter", "container: {side: periodic, box: [0.04, 0.04], diameter: 0.02}\n",
                 {"'container.diameter'", "got '0.02' m", "no diameter unless container.side is cylinder", "periodic"}},
        BadScene{"periodic_with_a_bad_cylinder_diameter",
                 "container: {side: periodic, box: [0.04, 0.04], diameter: wide}\n",
                 {"'container.diameter'", "got 'wide', expected", "no diameter unless container.side is cylinder"}},
        BadScene{"more_batches_than_particles",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 3, batches: 5}\n",
                 {"feeding.batches", "at most feeding.particles"}},
        BadScene{"particles_on_top_of_each_other",
                 "particles:\n  list:\n    - {position: [0, 0, 0.01]}\n    - {position: [0, 0, 0.0101]}\n",
                 {"particles.list[1]", "particles.list[0]"}},
        BadScene{"particle_outside_the_cylinder",
                 "container: {side: cylinder, diameter: 0.02}\nparticles:\n  list:\n    - {position: [0.05, 0, 0.01]}\n",
                 {"particles.list[0].position", "got [0.05, 0, 0.01] m", "inside the cylinder"}},
        BadScene{"unknown_key", "colour: blue\n", {"'colour'", "unknown key"}},
        BadScene{"unknown_nested_key", "contact: {normal: {modle: viscoelastic}}\n",
                 {"contact.normal.modle", "unknown key"}},
        BadScene{"unknown_model", "contact: {normal: {model: hooke}}\n",
                 {"contact.normal.model", "viscoelastic", "restitution"}},
        BadScene{"duplicate_key", "seed: 1\nseed: 2\n", {"'seed'", "twice"}},
        // A key that is not a scalar is named by its text (it aborted the program: YAML::TypedBadConversion).
        BadScene{"non_scalar_key", "? [a]\n: 2\n", {"'[a]'", "unknown key"}},
        BadScene{"non_scalar_nested_key", "time:\n  ? {x: 1}\n  : 2\n", {"'time.{x: 1}'", "unknown key"}},
        // Typos with an empty (null) value are unknown keys too (they passed).
        BadScene{"typo_with_empty_value", "time:\n  step: 1.0e-5\n  duraton:\n", {"'time.duraton'", "unknown key"}},
        BadScene{"typo_map_with_empty_value", "particles:\n  materail:\n", {"'particles.materail'", "unknown key"}},
        BadScene{"typo_set_to_null", "walls: {material: {frcition: null}}\n", {"'walls.material.frcition'", "unknown key"}},
        // A quoted number is a string (docs/scene.md: a string where a number is expected is refused).
        BadScene{"quoted_number", "time: {step: \"1e-5\"}\n", {"'time.step'", "'1e-5'", "quoted", "a number > 0"}},
        BadScene{"single_quoted_number", "particles: {density: '2500'}\n", {"'particles.density'", "quoted"}},
        BadScene{"quoted_integer", "seed: \"3\"\n", {"'seed'", "quoted", "an integer"}},
        BadScene{"quoted_boolean", "time: {allow_unstable: \"true\"}\n", {"'time.allow_unstable'", "quoted", "true or false"}},
        BadScene{"quoted_vector_element", "gravity: [0, 0, \"-9.81\"]\n", {"'gravity'", "quoted", "3 finite numbers"}},
        BadScene{"quoted_list_element", "output: {sample_times: [0.1, \"0.2\"]}\n", {"'output.sample_times[1]'", "quoted"}},
        BadScene{"str_tagged_number", "time: {step: !!str 1e-5}\n", {"'time.step'", "a string"}},
        // A listed particle outside the periodic box [-L/2, L/2) is refused (it was wrapped silently), naming
        // the particle and the coordinate; the upper edge L/2 is outside, the lower edge -L/2 inside.
        BadScene{"outside_the_periodic_box",
                 "container: {side: periodic, box: [0.01, 0.01]}\nparticles:\n  list:\n    - {position: [0.5, 0, 0.001]}\n",
                 {"'particles.list[0].position'", "x = 0.5 m", "[-0.005, 0.005)", "container.box"}},
        BadScene{"on_the_upper_edge_of_the_periodic_box",
                 "container: {side: periodic, box: [0.01, 0.01]}\nparticles:\n  list:\n"
                 "    - {position: [-0.005, 0, 0.001]}\n    - {position: [0, 0.005, 0.001]}\n",
                 {"'particles.list[1].position'", "y = 0.005 m", "container.box"}},
        BadScene{"outside_the_periodic_z_period",
                 "container: {floor: false, side: periodic, box: [0.01, 0.01], period_z: 0.01}\ngravity: [0, 0, 0]\n"
                 "particles:\n  list:\n    - {position: [0, 0, 0.006]}\n",
                 {"'particles.list[0].position'", "z = 0.006 m", "container.period_z"}},
        // Inputs each in range whose derived scales are not finite: the mass underflows to 0 and the
        // stability limit was nan, which `dt >= limit` let pass.
        BadScene{"derived_scales_not_finite", "particles: {diameter: 1.0e-200}\n",
                 {"'particles.diameter' = 1e-200 m", "'gravity' = [0, 0, -9.81] m/s^2", "stability limit of time.step (s) = ",
                  "nan", "not finite"}},
        BadScene{"derived_scales_not_finite_even_if_unstable_allowed",
                 "time: {allow_unstable: true}\nparticles: {diameter: 1.0e-200}\n", {"'particles.diameter'", "not finite"}},
        // Conflicting keys name both, with their values and units.
        BadScene{"settle_times_conflict", "feeding: {settle: {min_time: 3}}\n",
                 {"'feeding.settle.max_time'", "got 2 s", "feeding.settle.min_time = 3 s", "conflict"}},
        BadScene{"particles_and_fill_height",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 100, fill_height: 0.05, batch_size: 10}\n",
                 {"'feeding.fill_height'", "got '0.05' m", "feeding.particles is '100'"}},
        BadScene{"batches_and_batch_size",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 100, batches: 4, batch_size: 10}\n",
                 {"'feeding.batch_size'", "got '10'", "feeding.batches is '4'"}},
        BadScene{"box_without_periodic", "container: {side: cylinder, diameter: 0.02, box: [0.01, 0.01]}\n",
                 {"'container.box'", "got [0.01, 0.01] m", "it is cylinder"}},
        // Every value of a dimensional key is quoted with its unit (some were bare numbers).
        BadScene{"period_z_too_short",
                 "container: {floor: false, side: periodic, box: [0.04, 0.04], period_z: 0.001}\ngravity: [0, 0, 0]\n",
                 {"'container.period_z'", "got 0.001 m", "0 (not periodic) or a length larger than"}},
        BadScene{"period_z_with_a_floor", "container: {side: periodic, box: [0.04, 0.04], period_z: 0.04}\n",
                 {"'container.period_z'", "got 0.04 m", "container.floor is true"}},
        BadScene{"fill_height_without_batch_size",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {fill_height: 0.05}\n",
                 {"'feeding.fill_height'", "got 0.05 m", "a feeding.batch_size"}},
        BadScene{"fill_height_without_a_side_wall", "feeding: {fill_height: 0.05, batch_size: 10}\n",
                 {"'feeding.fill_height'", "got 0.05 m", "a side wall"}},
        BadScene{"feeding_under_upward_gravity",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {fill_height: 0.05, batch_size: 10}\n"
                 "gravity: [0, 0, 9.81]\n",
                 {"'gravity'", "got [0, 0, 9.81] m/s^2", "(< 0 m/s^2)", "feeding.fill_height is 0.05 m"}},
        // The insertion keys at and past their bounds (docs/scene.md, feeding: insertion_packing in (0, 0.5],
        // insertion_gap >= 0, initial_velocity three finite numbers).
        BadScene{"insertion_packing_zero",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10, insertion_packing: 0}\n",
                 {"'feeding.insertion_packing'", "got '0'", "(0, 0.5]"}},
        BadScene{"insertion_packing_above_one_half",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10, insertion_packing: 0.51}\n",
                 {"'feeding.insertion_packing'", "got '0.51'", "(0, 0.5]"}},
        // So small that a batch's region would be 2^30 diameters tall (10 spheres in D = 10 d: 1.3e8 m at 1e-12;
        // insertion.cpp's int cell index would overflow).
        BadScene{"insertion_packing_absurdly_small",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10, insertion_packing: 1e-12}\n",
                 {"'feeding.insertion_packing'", "got '1e-12'", "below 2^30 particle diameters", "a batch of 10 needs"}},
        BadScene{"insertion_gap_negative",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10, insertion_gap: -1e-3}\n",
                 {"'feeding.insertion_gap'", "got '-1e-3'", ">= 0"}},
        BadScene{"initial_velocity_not_finite",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10, initial_velocity: [0, 0, .nan]}\n",
                 {"'feeding.initial_velocity'", "[0, 0, .nan]", "finite"}},
        // A key whose model is switched off (docs/scene.md): read and ignored before, refused now.
        BadScene{"rolling_friction_without_a_rolling_model",
                 "particles: {material: {rolling_friction: 6.0e-6}}\ncontact: {rolling: {model: none}}\n",
                 {"'particles.material.rolling_friction'", "got '6.0e-6' m", "contact.rolling.model none",
                  "own_omega or relative_omega", "rolling_friction: 0"}},
        BadScene{"wall_rolling_friction_without_a_rolling_model",
                 "particles: {material: {rolling_friction: 0}}\nwalls: {material: {rolling_friction: 3.0e-6}}\n"
                 "contact: {rolling: {model: none}}\n",
                 {"'walls.material.rolling_friction'", "got '3.0e-6' m", "contact.rolling.model none"}},
        BadScene{"damping_prefactor_of_an_elastic_contact",
                 "contact: {normal: {dissipation_time: 0, damping_prefactor: 1.0}}\n",
                 {"'contact.normal.damping_prefactor'", "got '1.0'", "its default 1.5", "dissipation_time 0"}},
        BadScene{"tangential_damping_without_friction",
                 "particles: {material: {sliding_friction: 0}}\nwalls: {material: {sliding_friction: 0}}\n"
                 "contact: {tangential: {damping_ratio: 0.5}}\n",
                 {"'contact.tangential.damping_ratio'", "got '0.5'", "a damping_ratio of 0", "sliding_friction > 0"}},
        BadScene{"lever_arm_without_friction",
                 "particles: {material: {sliding_friction: 0}}\n"
                 "contact: {tangential: {lever_arm: radius_minus_half_overlap}}\n",
                 {"'contact.tangential.lever_arm'", "got 'radius_minus_half_overlap'", "lever_arm radius"}},
        BadScene{"duration_of_a_feeding_run",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {particles: 10}\ntime: {duration: 0.5}\n",
                 {"'time.duration'", "got 0.5 s", "expected 0 in a feeding scene", "for plain runs"}},
        BadScene{"snapshots_of_a_feeding_run",
                 "container: {side: cylinder, diameter: 0.02}\nfeeding: {fill_height: 0.01, batch_size: 10}\n"
                 "output: {sample_interval: 1.0e-3}\n",
                 {"'output.sample_interval'", "got 0.001 s", "feeding.fill_height is given", "writes no snapshots"}},
        // Without a floor or a cylinder no particle touches a wall (periodic sides are none): the wall material
        // was read and ignored. Refused at another value than the particle material's, its default.
        BadScene{"wall_material_without_walls",
                 "container: {floor: false}\ngravity: [0, 0, 0]\nwalls: {material: {sliding_friction: 0.5}}\n",
                 {"'walls.material.sliding_friction'", "got '0.5'", "the particle material's 0.3 (its default)",
                  "a scene without walls", "container.floor is false", "container.side is none"}},
        BadScene{"wall_material_in_a_periodic_box_without_a_floor",
                 "container: {floor: false, side: periodic, box: [0.01, 0.01]}\ngravity: [0, 0, 0]\n"
                 "walls: {material: {youngs_modulus: 1.0e9}}\n",
                 {"'walls.material.youngs_modulus'", "got '1.0e9' Pa", "the particle material's 10000000 Pa",
                  "periodic sides are no walls"}},
        // The seed and the diameter spread are the fed particles': a plain run read them and ignored them.
        BadScene{"seed_of_a_plain_run", "seed: 5\ntime: {duration: 0.01}\n",
                 {"'seed'", "got 5", "expected 1 (its default) in a plain run", "same run"}},
        BadScene{"diameter_spread_of_a_plain_run", "particles: {diameter_spread: 0.2}\n",
                 {"'particles.diameter_spread'", "got 0.2", "expected 0 (its default) in a plain run",
                  "fed particles' diameters"}},
        // A value written over several lines is quoted on one line.
        BadScene{"block_list_quoted_inline", "time:\n  step:\n    - 1\n    - 2\n", {"'time.step'", "got [1, 2], expected"}},
        BadScene{"empty_file", "", {"empty"}},
        BadScene{"only_a_comment", "# nothing here\n", {"empty"}},
        BadScene{"a_list_not_a_map", "- seed\n- 1\n", {"a map of keys"}},
        BadScene{"binary_garbage", kBinary, {}}));

}  // namespace
