// The simulated system: particle state, container, neighbour list, contact law and the integrator.
// The time loop (step) allocates nothing once the list has reached its working size.
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "boundary/container.hpp"
#include "law/contact_law.hpp"
#include "law/contact_models.hpp"
#include "law/material.hpp"
#include "particles.hpp"
#include "search/neighbor_list.hpp"

namespace dem {

class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SystemSettings {
  double dt_s = 1.69e-5;
  Vec3 gravity_m_s2{0, 0, -9.81};
  double skin_m = 2e-4;
  Material particle_material;
  Material wall_material;
  Container container;
  ContactModelSettings contact;
};

// Per-pair results of the last force evaluation, aligned with the neighbour list (observers read them).
// Only in_contact is written for every pair: the other fields of pair k are meaningful only where
// in_contact[k] != 0 (the time loop does not clear them for open pairs). Consumers must check the flag.
// The details (force_on_i, tangential_on_i, normal_N, sliding) are for observers only: System::advance
// leaves them out on all but its last step (System::contact_details_current says whether they belong to the
// last step). The time loop itself stores force_on_i and torque_on_j only for a pair whose partner lies in a
// later sweep block (step/forces.cpp), whose second pass adds them to the partner; torque_on_j is not an output.
struct PairForces {
  std::vector<Vec3> force_on_i;       // detail: total contact force on i (N); j receives the opposite
  std::vector<Vec3> tangential_on_i;  // detail: tangential part (N)
  std::vector<Vec3> torque_on_j;      // internal: N m (tangential + rolling) on j
  std::vector<double> normal_N;       // detail: |F_n|
  std::vector<std::uint8_t> in_contact;
  std::vector<std::uint8_t> sliding;  // detail
};

// Per-particle results and histories of the wall contacts (at most one per wall and particle). overlap_m
// (> 0 for a contact) and history are the time loop's; force, tangential, normal_N and sliding are details
// for observers, written like PairForces' on the last step of System::advance (and by compute_forces), so
// they belong to the last recorded evaluation; a slot whose contact opens is cleared at once.
struct WallContacts {
  enum Wall { Floor = 0, Cylinder = 1, Count = 2 };
  HistoryStore history[Count];  // the law's slots (law/history.hpp), one contact per particle
  std::vector<Vec3> force[Count];       // on the particle (N)
  std::vector<Vec3> tangential[Count];  // tangential part (N)
  std::vector<double> normal_N[Count];
  std::vector<double> overlap_m[Count];
  std::vector<std::uint8_t> sliding[Count];
  void resize(std::size_t n);
};

class System;

// What one force evaluation does besides the forces (see System::step and System::advance).
struct ForcePass {
  // Non-zero: also the second half kick of a velocity-Verlet step, v += half_kick_s F/m, w += half_kick_s T/I.
  double half_kick_s = 0;
  // Also write the details the observers read (PairForces: tangential_on_i, normal_N, sliding; WallContacts:
  // force, tangential, normal_N, sliding).
  bool record_details = true;
  // After the half kick, also the next step's first half kick and drift (v += half_kick_s F/m again,
  // x += dt v) and its displacement check; needs half_kick_s != 0. compute() then returns whether some
  // particle moved more than half the skin since the last neighbour build (or a position is not finite).
  bool drift_next_step = false;
  // Advance the tangential histories (rotation into the tangent plane, increment u_t dt, Coulomb cap), as a
  // step's force evaluation does. False: evaluate each contact with its stored history and write no
  // history back, so that a measurement does not change the state (System::prepare; docs/physics.md §12).
  bool advance_history = true;
};

// Which kernel evaluates the contacts (step/forces.cpp): one compiled for the scene's combination of laws (the
// whitelist kCompiledCombinations in step/forces.cpp), or the generic one, which calls the registered laws through their
// type-erased form (the same arithmetic, so the same results, but slower).
enum class ForceKernel { Compiled, Generic };
const char* force_kernel_name(ForceKernel kernel);  // "compiled" or "generic"

// The compiled force computation for one law and one set of boundaries (see step/forces.cpp).
class ForceModel {
 public:
  virtual ~ForceModel() = default;
  virtual ForceKernel kernel() const = 0;
  // The history slots of the law (law/history.hpp): the neighbour list and the wall slots store these.
  virtual HistoryLayout history_layout() const = 0;
  // Computes the contact forces and torques of every particle, then what `pass` asks for. Returns the
  // displacement check of the drift when pass.drift_next_step is set, false otherwise.
  virtual bool compute(System& system, const ForcePass& pass) = 0;
  virtual std::string name() const = 0;
};
std::unique_ptr<ForceModel> make_force_model(const SystemSettings& settings);

class System {
 public:
  // A pair or wall overlap above this fraction of the smaller radius stops the run (SimulationError) at the
  // next neighbour rebuild: the time step is too large for the stiffness or the impact speed.
  static constexpr double max_overlap_fraction = 0.25;
  // Every this many steps the mechanical energy (kinetic + gravitational + Hertz elastic) is compared with
  // the previous check's (check_energy_growth). Cheap: two passes over the particles and one over the
  // pairs per 50 steps (its share of the step: bench/BENCHMARKS.md).
  static constexpr std::uint64_t energy_check_interval = 50;
  // Where advance() checks the energy: every energy_check_interval steps (counted from the last check), or
  // on its last step, and within it only if 4 x energy_check_interval steps pass without one. The settling
  // protocol advances one settle check interval at a time (118 steps in the study) with LastStep: its
  // energy check then falls on the step that ends the fused kick and drift anyway, so it costs no pass over
  // the particles of its own, and it runs about half as often.
  enum class EnergyCheckAt { Interval, LastStep };

  explicit System(const SystemSettings& settings);

  // Adds a particle; the neighbour list is rebuilt at the next step.
  void add_particle(const Vec3& x, const Vec3& v, const Vec3& w, double radius_m, double density_kg_m3);

  // Computes forces for the current state (call once after adding particles, before the first step).
  // Also used to refresh the observers' per-contact forces. It does not advance the tangential histories
  // (a measurement must not change the state it measures, docs/physics.md §12): calling it twice leaves the
  // state as it was; only the forces and torques (and the per-contact results) are those of this state.
  void prepare();
  // Restores a checkpointed state: the neighbour list as saved, no rebuild pending.
  void restore_neighbors(std::vector<std::uint32_t> rows, std::vector<std::uint32_t> partners,
                         HistoryStore histories, std::vector<Vec3> reference_positions);
  // One velocity-Verlet step (translation and rotation; Allen & Tildesley, as LAMMPS fix nve/sphere).
  void step();
  // `steps` steps, bitwise the same state as calling step() that many times, but faster: the drift of each
  // step is done in the previous step's last pass over the particles (not across an energy check, which
  // needs the full-step velocities), and the observers' per-contact details (PairForces) are written on
  // the last step only. Between the calls the state is complete, as after step().
  void advance(std::uint64_t steps, EnergyCheckAt energy_check_at = EnergyCheckAt::Interval);
  // Steps until `duration_s` of simulated time has passed (rounded to whole steps).
  void run_for(double duration_s);
  // True when the per-contact details (PairForces) belong to the last force evaluation; take_snapshot
  // refuses a state where they do not.
  bool contact_details_current() const { return contact_details_current_; }

  double kinetic_energy_J() const;       // translational + rotational
  double translational_energy_J() const;
  double potential_energy_J() const;     // gravitational, relative to z = 0
  double elastic_energy_J() const;       // Hertz normal springs, (2/5) k_H delta^{5/2} per contact
  Vec3 total_momentum() const;

  // Positions and velocities may be changed freely between steps. Radii, masses and inertias enter the
  // neighbour list and the equal-sphere constants at a build: after changing them call invalidate_neighbors().
  Particles& particles() { return particles_; }
  const Particles& particles() const { return particles_; }
  const NeighborList& neighbors() const { return neighbors_; }
  const PairForces& pair_forces() const { return pair_forces_; }
  const WallContacts& wall_contacts() const { return wall_contacts_; }
  const SystemSettings& settings() const { return settings_; }
  const Container& container() const { return settings_.container; }
  const PairCoefficients& particle_particle() const { return particle_particle_; }
  const PairCoefficients& particle_wall() const { return particle_wall_; }
  // The energy check's allowance for stored tangential energy: the free energy it lets E rise by is kinetic +
  // elastic x this, max(1, (3/8) mu^2 E*/G*) over both kinds of contact (check_energy_growth, system.cpp).
  double energy_check_elastic_factor() const;
  double time_s() const { return time_s_; }
  std::uint64_t step_count() const { return steps_; }
  std::string force_model_name() const { return force_model_->name(); }
  ForceKernel force_kernel() const { return force_model_->kernel(); }
  // The law's history slots (law/history.hpp), as the neighbour list and the wall slots store them.
  HistoryLayout history_layout() const { return force_model_->history_layout(); }
  // For restarts: restore the clock and step counter.
  // (The energy check's interval then counts from `steps`.)
  void set_clock(double time_s, std::uint64_t steps) {
    time_s_ = time_s;
    steps_ = steps;
    energy_check_step_ = steps;
  }
  // The step of the last energy check (0 before the first).
  std::uint64_t last_energy_check_step() const { return energy_check_step_; }
  // Histories of the neighbour list and the wall contacts, for checkpoints.
  // (Whoever writes pair histories through it may leave a history on a pair that records no contact: the
  // next force evaluation then clears every open pair's history, not only those of contacts that opened.)
  NeighborList& mutable_neighbors() {
    pair_histories_unchecked_ = true;
    return neighbors_;
  }
  // (Whoever writes wall histories through it may leave a history in a slot that records no contact: the
  // next force evaluation then checks every slot, not only the ones in contact at the last step.)
  WallContacts& mutable_wall_contacts() {
    wall_slots_unchecked_ = true;
    return wall_contacts_;
  }
  // Forces the neighbour list to be rebuilt (e.g. after particles were added or restored).
  void invalidate_neighbors() { rebuild_pending_ = true; }

  // Renumbers the particles: the particle at new index q is the one at old index order[q] (a permutation).
  // Every per-particle array, the wall contacts and the neighbour list (pairs, histories, the positions of the
  // last build) follow, so the simulated system is the same and the list is rebuilt at the same steps; only
  // the order of the force sums, and so the last bits, change. The per-pair results read no contact
  // (in_contact = 0) until the next force evaluation. Call it with the list up to date (after prepare() or
  // a step, not between add_particle and the next step): otherwise it throws std::logic_error.
  void reorder(const std::vector<std::uint32_t>& order);
  // Renumbers the particles in spatial order: layers one largest diameter thick from the bottom, rows in y
  // within a layer, then x (ties keep their order). Neighbours then lie close in the arrays, so the force
  // sweep reads their state from the caches; see bench/BENCHMARKS.md for what it buys.
  void sort_spatially();

 private:
  template <class Law, bool Periodic, bool Floor, bool Cylinder>
  friend class CompiledForceModel;

  bool drift();  // first half kick and drift of step(); returns the displacement check
  // One particle's pieces of the velocity-Verlet step, shared by drift() and the force evaluation's second
  // pass (step/forces.cpp), which must give the same bits: v += h F/m, w += h T/I; x += dt v. (The displacement
  // check after the drift is NeighborList::moved_past_half_skin.)
  static void half_kick(Particles& p, std::size_t i, double half_dt) {
    p.velocity[i] += (half_dt / p.mass[i]) * p.force[i];
    p.angular_velocity[i] += (half_dt / p.inertia[i]) * p.torque[i];
  }
  static void drift_particle(Particles& p, std::size_t i, double dt) { p.position[i] += dt * p.velocity[i]; }
  void refresh_equal_spheres();
  void update_neighbors(bool moved_past_half_skin);
  void resize_pair_buffers();
  void compute_forces();
  void check_state() const;
  void check_overlaps() const;
  void check_energy_growth();

  SystemSettings settings_;
  PairCoefficients particle_particle_;
  PairCoefficients particle_wall_;
  Particles particles_;
  NeighborList neighbors_;
  PairForces pair_forces_;
  WallContacts wall_contacts_;
  mutable std::vector<double> energy_share_;  // elastic_energy_J's per-particle shares, reused
  std::unique_ptr<ForceModel> force_model_;
  double time_s_ = 0;
  std::uint64_t steps_ = 0;
  bool rebuild_pending_ = true;
  bool contact_details_current_ = false;
  // Set at each neighbour build (radii and masses change only by adding particles, which forces
  // one): when every sphere is the same, the pair loop takes R_i + R_j, R*, sqrt(R*) and m* from here
  // instead of computing them per contact (the same operations on the same values, so the same bits).
  struct EqualSpheres {
    bool all_equal = false;
    double radius_m = 0, mass_kg = 0;
    double reach_m = 0, radius_eff_m = 0, sqrt_radius_eff = 0, mass_eff_kg = 0;
  } equal_spheres_;
  // A wall slot holds a history only if it recorded a contact (overlap_m > 0) at the last evaluation, so a
  // sweep clears only those; false once a full sweep has checked every slot (see mutable_wall_contacts).
  bool wall_slots_unchecked_ = true;
  // Likewise for the pairs: an open pair's history is zero (the sweep clears it when its contact opens, and
  // in_contact says which pairs were contacts), except after a rebuild, a restore, a renumbering or
  // mutable_neighbors(), which leave in_contact stale; then the next sweep clears every open pair's history.
  bool pair_histories_unchecked_ = true;
  // The previous energy check (check_energy_growth): particle count, mechanical and free energy, step.
  std::size_t energy_check_particles_ = 0;
  double energy_check_mechanical_J_ = 0;
  double energy_check_free_J_ = 0;
  std::uint64_t energy_check_step_ = 0;
};

}  // namespace dem
