#include "boundary/walls.hpp"
#include "law/scales.hpp"
#include "step/parallel.hpp"
#include "step/system.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace dem {

void WallContacts::resize(std::size_t n) {
  for (int w = 0; w < Count; ++w) {
    history[w].resize(n);
    force[w].resize(n, Vec3::Zero());
    tangential[w].resize(n, Vec3::Zero());
    normal_N[w].resize(n, 0.0);
    overlap_m[w].resize(n, 0.0);
    sliding[w].resize(n, 0);
  }
}

System::System(const SystemSettings& settings)
    : settings_(settings),
      particle_particle_(mix(settings.particle_material, settings.particle_material, settings.particle_material)),
      particle_wall_(mix(settings.particle_material, settings.wall_material, settings.wall_material)),
      force_model_(make_force_model(settings)) {
  const HistoryLayout layout = force_model_->history_layout();
  neighbors_.set_history_layout(layout);
  for (int w = 0; w < WallContacts::Count; ++w) wall_contacts_.history[w].set_layout(layout);
}

void System::add_particle(const Vec3& x, const Vec3& v, const Vec3& w, double radius_m, double density_kg_m3) {
  particles_.add(x, v, w, radius_m, density_kg_m3);
  wall_contacts_.resize(particles_.size());
  rebuild_pending_ = true;
}

void System::update_neighbors(bool moved_past_half_skin) {
  if (!rebuild_pending_ && !moved_past_half_skin) return;
  check_state();
  if (settings_.container.periodic())
    for (auto& x : particles_.position) x = settings_.container.wrap(x);
  neighbors_.build(particles_, settings_.container, settings_.skin_m);
  resize_pair_buffers();
  refresh_equal_spheres();
  rebuild_pending_ = false;
  check_overlaps();
}

void System::refresh_equal_spheres() {
  const Particles& p = particles_;
  EqualSpheres e;
  e.all_equal = p.size() > 0;
  if (e.all_equal) {
    e.radius_m = p.radius[0];
    e.mass_kg = p.mass[0];
    for (std::size_t i = 1; i < p.size() && e.all_equal; ++i)
      e.all_equal = p.radius[i] == e.radius_m && p.mass[i] == e.mass_kg;
    // The pair loop's own expressions (step/forces.cpp), evaluated once.
    e.reach_m = e.radius_m + e.radius_m;
    e.radius_eff_m = e.radius_m * e.radius_m / e.reach_m;
    e.sqrt_radius_eff = std::sqrt(e.radius_eff_m);
    e.mass_eff_kg = reduced(e.mass_kg, e.mass_kg);
  }
  equal_spheres_ = e;
}

void System::compute_forces() {
  update_neighbors(neighbors_.needs_rebuild(particles_));
  ForcePass pass;
  pass.advance_history = false;  // a measurement: the histories stay as they are
  force_model_->compute(*this, pass);
  contact_details_current_ = true;
  wall_slots_unchecked_ = false;
  pair_histories_unchecked_ = false;
}

void System::prepare() { compute_forces(); }

void System::restore_neighbors(std::vector<std::uint32_t> rows, std::vector<std::uint32_t> partners,
                               HistoryStore histories, std::vector<Vec3> reference_positions) {
  neighbors_.restore(std::move(rows), std::move(partners), std::move(histories), std::move(reference_positions),
                     settings_.skin_m);
  resize_pair_buffers();
  rebuild_pending_ = false;
  contact_details_current_ = false;
}

void System::reorder(const std::vector<std::uint32_t>& order) {
  const std::size_t n = particles_.size();
  if (order.size() != n) throw std::invalid_argument("System::reorder: the order must list every particle once");
  // A list built before particles were added would carry its histories over by the old indices at the next
  // rebuild: renumber only once it covers every particle (after prepare() or a step).
  if (!neighbors_.row_start.empty() && neighbors_.row_start.size() != n + 1)
    throw std::logic_error("System::reorder: particles were added since the last neighbour build; call prepare() first");
  std::vector<std::uint32_t> new_index(n, std::numeric_limits<std::uint32_t>::max());
  for (std::size_t q = 0; q < n; ++q) {
    if (order[q] >= n || new_index[order[q]] != std::numeric_limits<std::uint32_t>::max())
      throw std::invalid_argument("System::reorder: the order must list every particle once");
    new_index[order[q]] = static_cast<std::uint32_t>(q);
  }
  auto permute = [&](auto& v) {
    if (v.size() != n) return;
    std::remove_reference_t<decltype(v)> w(n);
    for (std::size_t q = 0; q < n; ++q) w[q] = v[order[q]];
    v = std::move(w);
  };
  Particles& p = particles_;
  for (auto* v : {&p.position, &p.velocity, &p.angular_velocity, &p.force, &p.torque}) permute(*v);
  for (auto* v : {&p.radius, &p.mass, &p.inertia}) permute(*v);
  for (int w = 0; w < WallContacts::Count; ++w) {
    HistoryStore& history = wall_contacts_.history[w];
    if (history.size() == n) {
      HistoryStore permuted(history.layout());
      permuted.resize(n);
      for (std::size_t q = 0; q < n; ++q) permuted.copy_from(q, history, order[q]);
      history.swap(permuted);
    }
    permute(wall_contacts_.force[w]);
    permute(wall_contacts_.tangential[w]);
    permute(wall_contacts_.normal_N[w]);
    permute(wall_contacts_.overlap_m[w]);
    permute(wall_contacts_.sliding[w]);
  }
  if (neighbors_.row_start.size() == n + 1) {
    neighbors_.renumber(new_index);
    std::fill(pair_forces_.in_contact.begin(), pair_forces_.in_contact.end(), std::uint8_t{0});
    contact_details_current_ = false;
    pair_histories_unchecked_ = true;
  }
}

void System::sort_spatially() {
  const Particles& p = particles_;
  const std::size_t n = p.size();
  if (n == 0) return;
  double max_radius = 0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max());
  for (std::size_t i = 0; i < n; ++i) {
    max_radius = std::max(max_radius, p.radius[i]);
    lo = lo.cwiseMin(p.position[i]);
  }
  const double cell = 2 * max_radius;
  struct Key {
    std::int64_t z, y, x;
    std::uint32_t index;
  };
  std::vector<Key> keys(n);
  // A non-finite coordinate (a blown-up run, stopped at the next rebuild) sorts last instead of overflowing.
  auto cell_of = [&](double x) {
    const double c = std::floor(x / cell);
    return std::isfinite(c) && std::abs(c) < 1e15 ? static_cast<std::int64_t>(c) : std::numeric_limits<std::int64_t>::max();
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - lo;
    keys[i] = {cell_of(d.z()), cell_of(d.y()), cell_of(d.x()), static_cast<std::uint32_t>(i)};
  }
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.z != b.z) return a.z < b.z;
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    return a.index < b.index;
  });
  std::vector<std::uint32_t> order(n);
  for (std::size_t q = 0; q < n; ++q) order[q] = keys[q].index;
  reorder(order);
}

void System::resize_pair_buffers() {
  const std::size_t pairs = neighbors_.pair_count();
  // New slots start at zero: open pairs are not cleared each step, and the force sweep reads (and masks) them.
  // With room to grow (make_room, types.hpp): the six buffers are 16 MB for the base packing.
  for (auto* v : {&pair_forces_.force_on_i, &pair_forces_.tangential_on_i, &pair_forces_.torque_on_j}) {
    make_room(*v, pairs);
    v->resize(pairs, Vec3::Zero());
  }
  make_room(pair_forces_.normal_N, pairs);
  make_room(pair_forces_.in_contact, pairs);
  make_room(pair_forces_.sliding, pairs);
  pair_forces_.normal_N.resize(pairs, 0.0);
  pair_forces_.in_contact.resize(pairs);
  pair_forces_.sliding.resize(pairs);
  pair_histories_unchecked_ = true;  // the flags belong to the old list
}

// Velocity Verlet: half kick, drift, new forces, half kick. Forces that depend on velocity (damping) see the
// half-step velocity, the usual DEM choice (LAMMPS fix nve/sphere). The drift loop also does the neighbour
// list's displacement check (NeighborList::needs_rebuild), and the force evaluation's second pass applies
// the second half kick, so that a step has three passes over the particles (drift, force sweep, second
// pass); advance() folds the drift into the previous step's second pass.
bool System::drift() {
  const double dt = settings_.dt_s;
  const double half = 0.5 * dt;
  Particles& p = particles_;
  const std::size_t n = p.size();
  const std::vector<Vec3>& reference = neighbors_.reference_positions();
  const bool have_reference = reference.size() == n;
  const double limit_sq = neighbors_.half_skin_sq();
  bool moved = !have_reference;
#pragma omp parallel for schedule(static) reduction(|| : moved) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    half_kick(p, i, half);
    drift_particle(p, i, dt);
    // A non-finite position also forces a rebuild, and with it check_state.
    if (have_reference && NeighborList::moved_past_half_skin(p.position[i], reference[i], limit_sq)) moved = true;
  }
  return moved;
}

void System::step() { advance(1); }

void System::advance(std::uint64_t steps, EnergyCheckAt energy_check_at) {
  const bool at_last_step = energy_check_at == EnergyCheckAt::LastStep;
  const std::uint64_t check_gap = at_last_step ? 4 * energy_check_interval : energy_check_interval;
  const double half = 0.5 * settings_.dt_s;
  bool drifted = false, moved = false;
  for (std::uint64_t s = 0; s < steps; ++s) {
    if (!drifted) moved = drift();
    // The clock advances before the checks at a rebuild, so that their messages give the time of the drifted state.
    ++steps_;
    time_s_ = static_cast<double>(steps_) * settings_.dt_s;
    update_neighbors(moved);
    const bool last = s + 1 == steps;
    const bool energy_check = (at_last_step && last) || steps_ - energy_check_step_ >= check_gap;
    ForcePass pass;
    pass.half_kick_s = half;
    pass.record_details = last;
    pass.drift_next_step = !last && !energy_check;
    contact_details_current_ = false;
    moved = force_model_->compute(*this, pass);
    contact_details_current_ = last;
    wall_slots_unchecked_ = false;
    pair_histories_unchecked_ = false;
    drifted = pass.drift_next_step;
    if (energy_check) check_energy_growth();
  }
}

void System::run_for(double duration_s) {
  advance(static_cast<std::uint64_t>(std::llround(duration_s / settings_.dt_s)));
}

namespace {
// The clause every blow-up message ends with, with the Rayleigh time of the particle (law/scales.hpp).
std::string likely_cause(const Particles& p, std::size_t i, const Material& m, double dt_s) {
  const double r = p.radius[i];
  const double rho = p.mass[i] / (4.0 / 3.0 * M_PI * r * r * r);
  const double rayleigh = rayleigh_time(r, rho, m);
  std::ostringstream s;
  s << "time step too large for the stiffness or impact speed (dt/T_R = " << dt_s / rayleigh << ", dt = " << dt_s
    << " s, T_R = " << rayleigh << " s)";
  return s.str();
}
}  // namespace

// Checked at each neighbour rebuild (cheap there): a non-finite value or a particle that left the container
// means the run can no longer be trusted, so it stops with a message naming the particle. The drift loop
// treats a non-finite displacement as "moved past half the skin", so a NaN forces a rebuild, and this check,
// in the step it appears.
void System::check_state() const {
  const Particles& p = particles_;
  const Container& c = settings_.container;
  const std::size_t n = p.size();
  // The first particle in index order that fails, found in parallel (the message is the same with any
  // number of threads), then described.
  auto non_finite = [&](std::size_t i) {
    return !p.position[i].allFinite() || !p.velocity[i].allFinite() || !p.angular_velocity[i].allFinite();
  };
  const FloorWall floor = FloorWall::of(c);
  const CylinderWall cylinder = CylinderWall::of(c);
  auto fell_through_floor = [&](std::size_t i) { return c.floor && floor.passed(p.position[i], p.radius[i]); };
  auto passed_cylinder = [&](std::size_t i) { return c.cylinder() && cylinder.passed(p.position[i], p.radius[i]); };
  std::size_t first = n;
#pragma omp parallel for reduction(min : first) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i)
    if (non_finite(i) || fell_through_floor(i) || passed_cylinder(i)) first = std::min(first, i);
  if (first == n) return;
  const std::size_t i = first;
  std::ostringstream msg;
  if (non_finite(i)) {
    msg << "particle " << i << " has a non-finite position or velocity at t = " << time_s_
        << " s: the integration blew up; " << likely_cause(p, i, settings_.particle_material, settings_.dt_s);
  } else {
    const std::string where = passed_cylinder(i) ? "passed through the cylinder wall" : "fell through the floor";
    msg << "particle " << i << " " << where << " at t = " << time_s_ << " s (position " << p.position[i].transpose()
        << " m, left the container): " << likely_cause(p, i, settings_.particle_material, settings_.dt_s);
  }
  throw SimulationError(msg.str());
}

// Kinetic energy growth with no source. The walls are fixed and every contact force is conservative (Hertz
// spring, the tangential spring below its Coulomb limit) or dissipative (damping, sliding, rolling
// friction), so the mechanical energy E = kinetic + gravitational + Hertz elastic can only fall, except for
// the tangential springs' stored energy, which E leaves out. Against the normal spring's (2/5) F_n delta_n
// (F_n = k_H delta_n^{3/2}), a tangential spring loaded to its Coulomb limit holds, for the
// Mindlin-Deresiewicz law (law/contact_law.hpp), the integral of mu F_n [1 - (1 - s/s_max)^{3/2}] ds up to
// s_max = mu E*/(4 G*) delta_n, 0.6 mu F_n s_max: a ratio of (3/8) mu^2 E*/G*; for the linear spring,
// (mu F_n)^2 / (2 k_t) with k_t = 8 G* sqrt(R* delta_n): (5/24) mu^2 E*/G* (both integrated by the test
// EnergyCheck.StoredTangentialEnergyAtTheCoulombLimitIsTheBoundTheCheckUses). For like materials
// E*/G* = 2 (2 - nu)/(1 - nu), 4.82 at the paper's nu = 0.29: the stored tangential energy is at most
// 1.81 mu^2 of the normal elastic energy, so at most the elastic energy for mu <= 0.74 (the study's
// mu <= 0.5: 0.45 of it). Hence: between two checks (energy_check_interval steps apart) E cannot rise by
// more than the free energy of the earlier check, kinetic + elastic x max(1, stored_tangential_energy_ratio)
// of the particle-particle and particle-wall contacts (law/material.hpp; the factor is 1 up to mu = 0.74 and
// grows as mu^2 beyond, where a release of stored tangential energy could exceed the elastic energy and raise
// a false alarm; energy_check_elastic_factor()). A rise beyond it, plus a floor of
// 0.1 % of m g d per particle for round-off, is an instability of the integration (dt too large for a
// contact's stiffness, as in the rotational mode of the tangential spring, which spins a particle up
// without moving it and so never triggers the rebuild checks). Growth is exponential in a blow-up, so it
// is caught within a few intervals. Adding particles is a source: the check then starts again from the
// new state.
double System::energy_check_elastic_factor() const {
  return std::max({1.0, stored_tangential_energy_ratio(particle_particle_), stored_tangential_energy_ratio(particle_wall_)});
}

void System::check_energy_growth() {
  const Particles& p = particles_;
  const std::size_t n = p.size();
  const double kinetic = kinetic_energy_J();
  const double elastic = elastic_energy_J();
  const double mechanical = kinetic + potential_energy_J() + elastic;
  if (n == energy_check_particles_ && n > 0 && std::isfinite(mechanical)) {
    double mass = 0, diameter = 0;
    for (std::size_t i = 0; i < n; ++i) {
      mass += p.mass[i];
      diameter += 2 * p.radius[i];
    }
    const double floor_J = 1e-3 * mass * settings_.gravity_m_s2.norm() * diameter / static_cast<double>(n);
    const double allowed = energy_check_mechanical_J_ + energy_check_free_J_ + floor_J;
    if (mechanical > allowed) {
      std::size_t fastest = 0;
      double most = -1;
      for (std::size_t i = 0; i < n; ++i) {
        const double e = p.mass[i] * p.velocity[i].squaredNorm() + p.inertia[i] * p.angular_velocity[i].squaredNorm();
        if (e > most) {
          most = e;
          fastest = i;
        }
      }
      std::ostringstream msg;
      msg << "the mechanical energy grew from " << energy_check_mechanical_J_ << " J (step " << energy_check_step_
          << ") to " << mechanical << " J (step " << steps_ << ", t = " << time_s_
          << " s) with no source, more than the free energy " << energy_check_free_J_
          << " J allows (kinetic energy growth: particle " << fastest << " is the most energetic, |v| = "
          << p.velocity[fastest].norm() << " m/s, |w| = " << p.angular_velocity[fastest].norm()
          << " rad/s): " << likely_cause(p, fastest, settings_.particle_material, settings_.dt_s);
      throw SimulationError(msg.str());
    }
  }
  energy_check_particles_ = n;
  energy_check_mechanical_J_ = mechanical;
  energy_check_free_J_ = kinetic + elastic * energy_check_elastic_factor();
  energy_check_step_ = steps_;
}

// Overlaps beyond max_overlap_fraction of the smaller radius, checked right after each rebuild with the new
// (complete) list. Why this bounds the detection: between two rebuilds no particle moves more than half the
// skin, so no pair overlap can grow by more than the skin (and no wall overlap by more than half of it)
// without a rebuild; an overlap that passes max_overlap_fraction * R + skin therefore always meets this
// check, in the step the rebuild happens. A blow-up (energy growing each step) moves particles by more than
// half a skin within a few steps, so it is caught then; a NaN forces a rebuild at once (see drift()).
// Physical overlaps are far below the threshold: static ~0.4% d, impacts at 2 m/s 6-7% d (docs/physics.md §3).
void System::check_overlaps() const {
  const Particles& p = particles_;
  const Container& c = settings_.container;
  const NeighborList& nl = neighbors_;
  // The message tells the two causes apart by the contact's own step bound at the overlap found
  // (contact_mode_bound: its normal and sticking tangential modes, the rotation counted, with their damping): a
  // step of more than half of it does not resolve the contact, and the overlap is the integration's (dt too
  // large). Below half, the contact is integrated well and the overlap is the Hertz contact's own: the particles
  // are too soft for their impact speed or load (a low Young's modulus, a large diameter or a large gravity with
  // the same modulus), which no smaller step mends.
  auto fail = [&](std::size_t i, const std::string& with, double fraction, double overlap_m, double reff,
                  double meff, const PairCoefficients& pair) {
    std::ostringstream msg;
    msg << "particle " << i << " overlaps " << with << " by " << 100 * fraction
        << "% of the smaller radius at t = " << time_s_ << " s (limit " << 100 * max_overlap_fraction << "%): ";
    const ContactModeBound bound = contact_mode_bound(pair, reff, meff, overlap_m, settings_.contact);
    if (settings_.dt_s < 0.5 * bound.critical_dt_s) {
      // The impact speed whose elastic Hertz overlap is this one: delta_max = (5 m* v^2 / (4 k_H))^{2/5}.
      const double k = hertz_constant(pair, reff);
      const double speed = std::sqrt(4.0 * k * std::pow(overlap_m, 2.5) / (5.0 * meff));
      msg << "the contact is resolved (dt = " << settings_.dt_s << " s is " << settings_.dt_s / bound.critical_dt_s
          << " of its stability bound at this overlap), so the overlap is the Hertz contact's own: the particles are "
             "too soft for their impact speed or load (an elastic impact at "
          << speed << " m/s overlaps this much; particles.material.youngs_modulus = "
          << settings_.particle_material.youngs_modulus_Pa
          << " Pa); a smaller time step does not help: stiffer particles, slower impacts (feeding.insertion_gap, "
             "feeding.initial_velocity) or a lower gravity do";
    } else {
      msg << likely_cause(p, i, settings_.particle_material, settings_.dt_s);
    }
    throw SimulationError(msg.str());
  };
  // The minimum image only with periodic sides: for the others it subtracts 0 * nearbyint(0) (three library
  // calls a pair, at every rebuild: 1.2 % of the base case's fill at avx2 in perf) and leaves the distance as
  // it is.
  const bool periodic = c.periodic();
  // Particle i's first excess (its pairs in order, then the floor, then the cylinder); with report, it throws.
  auto check = [&](std::size_t i, bool report) {
    const double ri = p.radius[i];
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::uint32_t j = nl.partner[k];
      const Vec3 separation = p.position[j] - p.position[i];
      const double overlap = ri + p.radius[j] - (periodic ? c.minimum_image(separation) : separation).norm();
      const double fraction = overlap / std::min(ri, p.radius[j]);
      if (fraction > max_overlap_fraction) {
        if (report)
          fail(i, "particle " + std::to_string(j), fraction, overlap, ri * p.radius[j] / (ri + p.radius[j]),
               p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]), particle_particle_);
        return true;
      }
    }
    const Vec3& x = p.position[i];
    if (c.floor) {
      const double overlap = FloorWall::of(c).overlap(x, ri);
      if (overlap / ri > max_overlap_fraction) {
        if (report) fail(i, "the floor", overlap / ri, overlap, ri, p.mass[i], particle_wall_);
        return true;
      }
    }
    if (c.cylinder()) {
      const double overlap = CylinderWall::of(c).overlap(x, ri);
      if (overlap / ri > max_overlap_fraction) {
        if (report) fail(i, "the cylinder wall", overlap / ri, overlap, ri, p.mass[i], particle_wall_);
        return true;
      }
    }
    return false;
  };
  // Searched in parallel for the first particle in index order, so the message does not depend on the threads.
  const std::size_t n = p.size();
  std::size_t first = n;
#pragma omp parallel for schedule(dynamic, 1024) reduction(min : first) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i)
    if (check(i, false)) first = std::min(first, i);
  if (first < n) check(first, true);
}

double System::translational_energy_J() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) e += 0.5 * particles_.mass[i] * particles_.velocity[i].squaredNorm();
  return e;
}

double System::kinetic_energy_J() const {
  double e = translational_energy_J();
  for (std::size_t i = 0; i < particles_.size(); ++i)
    e += 0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();
  return e;
}

double System::potential_energy_J() const {
  double e = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i)
    e -= particles_.mass[i] * settings_.gravity_m_s2.dot(particles_.position[i]);
  return e;
}

// Hertz elastic energy (2/5) k_H delta^{5/2} (integral of k_H delta^{3/2}); tangential springs are not included.
// Each particle's share (its row of pairs, then its wall contacts) is computed in parallel and the shares are
// summed in index order: the same bits with any number of threads.
double System::elastic_energy_J() const {
  const Particles& p = particles_;
  const NeighborList& nl = neighbors_;
  const std::size_t n = p.size();
  const bool listed = nl.row_start.size() == n + 1;
  auto hertz_energy = [](double k_hertz, double overlap) {  // (2/5) k delta^{5/2}, without std::pow's cost
    return 0.4 * k_hertz * (overlap * overlap * std::sqrt(overlap));
  };
  std::vector<double>& share = energy_share_;  // reused: the time loop allocates nothing
  share.assign(n, 0.0);
  // The same values, cheaper (the check runs every energy_check_interval steps, and cost 3 % of a settled
  // packing's steps: bench/BENCHMARKS.md, ninth session): the minimum image only with periodic sides (for the
  // others it subtracts 0 * nearbyint(0), three library calls a pair that leave d as it is), and for equal
  // spheres (equal_spheres_, current with the list) the pair's R_i + R_j and k_H computed once, by the same
  // expressions as per pair.
  const bool periodic = settings_.container.periodic();
  const EqualSpheres equal = equal_spheres_;
  const double equal_hertz = equal.all_equal ? hertz_constant(particle_particle_, equal.radius_eff_m) : 0.0;
#pragma omp parallel for schedule(dynamic, 1024) if (n >= min_parallel_particles())
  for (std::size_t i = 0; i < n; ++i) {
    double e = 0;
    if (listed)
      for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
        const std::uint32_t j = nl.partner[k];
        const Vec3 separation = p.position[j] - p.position[i];
        const Vec3 d = periodic ? settings_.container.minimum_image(separation) : separation;
        const double reach = equal.all_equal ? equal.reach_m : p.radius[i] + p.radius[j];
        const double overlap = reach - d.norm();
        if (overlap > 0) {
          if (equal.all_equal) {
            e += hertz_energy(equal_hertz, overlap);
          } else {
            const double reff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
            e += hertz_energy(hertz_constant(particle_particle_, reff), overlap);
          }
        }
      }
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double overlap = wall_contacts_.overlap_m[w][i];
      if (overlap > 0) e += hertz_energy(hertz_constant(particle_wall_, p.radius[i]), overlap);
    }
    share[i] = e;
  }
  double e = 0;
  for (double x : share) e += x;
  return e;
}

Vec3 System::total_momentum() const {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i) m += particles_.mass[i] * particles_.velocity[i];
  return m;
}

}  // namespace dem
