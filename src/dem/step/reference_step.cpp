#include "step/reference_step.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "boundary/walls.hpp"
#include "law/contact_law.hpp"
#include "law/registry.hpp"

namespace dem {

namespace {

// The contact of particle i with j (or a wall, j_radius = 0 and infinite mass): the law's inputs in the
// fast path's expressions (step/contact_batch.hpp: same operations, so the same bits), its output and its
// history, updated in place. arm_i and arm_j are the lever arms (contact.tangential.lever_arm: R or R - delta/2).
template <class Law>
ContactOutput evaluate(const Law& law, const PairCoefficients& c, const Particles& p, std::size_t i, const Vec3& normal,
                       double overlap, const Vec3* j_velocity, const Vec3* j_omega, double rj, double mj,
                       double dt, ContactHistory& history, double arm_i, double arm_j) {
  const double ri = p.radius[i];
  ContactInput in;
  in.overlap_m = overlap;
  in.normal = normal;
  in.omega_i = p.angular_velocity[i];
  if (j_velocity) {  // a pair: relative velocity of i's surface with respect to j's (docs/physics.md §2.1)
    in.omega_j = *j_omega;
    in.slip_velocity = (p.velocity[i] - *j_velocity) + (arm_i * in.omega_i + arm_j * in.omega_j).cross(normal);
    in.radius_eff_m = ri * rj / (ri + rj);
  } else {  // a wall: the j side at rest with infinite radius, mass and inertia (§2.6)
    in.slip_velocity = p.velocity[i] + (arm_i * in.omega_i).cross(normal);
    in.radius_eff_m = ri;
  }
  in.sqrt_radius_eff = std::sqrt(in.radius_eff_m);
  in.mass_eff_kg = reduced(p.mass[i], mj);
  in.dt_s = dt;
  return law(c, in, history);
}

template <class Law>
void step_with(const Law& law, ReferenceState& state, const SystemSettings& s) {
  Particles& p = state.particles;
  const std::size_t n = p.size();
  const double dt = s.dt_s, half = 0.5 * dt;
  const Container& box = s.container;
  const PairCoefficients pair = mix(s.particle_material, s.particle_material, s.particle_material);
  const PairCoefficients wall = mix(s.particle_material, s.wall_material, s.wall_material);
  const double infinite = std::numeric_limits<double>::infinity();
  const bool half_arm = half_overlap_lever_arm(s.contact);
  // The lever arm of a contact of sphere i (docs/physics.md §2.4), as the fast path's (step/forces.cpp).
  const auto arm = [&](std::size_t i, double overlap) { return half_arm ? p.radius[i] - 0.5 * overlap : p.radius[i]; };

  // 1. First half kick with the last forces, then the drift (§12).
  for (std::size_t i = 0; i < n; ++i) {
    p.velocity[i] += (half / p.mass[i]) * p.force[i];
    p.angular_velocity[i] += (half / p.inertia[i]) * p.torque[i];
    p.position[i] += dt * p.velocity[i];
  }

  // 2. Forces at the new positions: gravity, pairs, walls; model A's rolling torque per particle (§2.5).
  std::vector<double> rolling_resistance(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    p.force[i] = p.mass[i] * s.gravity_m_s2;
    p.torque[i] = Vec3::Zero();
  }
  std::map<std::pair<std::uint32_t, std::uint32_t>, ContactHistory> history;  // only the contacts stay
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 d = box.minimum_image(p.position[j] - p.position[i]);
      const double reach = p.radius[i] + p.radius[j];
      const double dist_sq = d.squaredNorm();
      if (!(dist_sq < reach * reach)) continue;  // not touching: a history is forgotten
      const double dist = std::sqrt(dist_sq);
      const auto key = std::make_pair(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
      const auto old = state.pair_history.find(key);
      ContactHistory h = old == state.pair_history.end() ? ContactHistory{} : old->second;
      const double overlap = reach - dist;
      const double arm_i = arm(i, overlap), arm_j = arm(j, overlap);
      const ContactOutput o = evaluate(law, pair, p, i, d / dist, overlap, &p.velocity[j], &p.angular_velocity[j],
                                       p.radius[j], p.mass[j], dt, h, arm_i, arm_j);
      history[key] = h;
      const Vec3 force_on_i = o.normal_force + o.tangential_force;
      const Vec3 n_cross_ft = (d / dist).cross(o.tangential_force);  // n x F_t, lever arms arm_i n and arm_j n
      p.force[i] += force_on_i;
      p.torque[i] += arm_i * n_cross_ft + o.rolling_torque_i;
      p.force[j] -= force_on_i;
      p.torque[j] += arm_j * n_cross_ft + o.rolling_torque_j;
      rolling_resistance[i] += o.rolling_resistance_Nm;
      rolling_resistance[j] += o.rolling_resistance_Nm;
    }
  }
  state.pair_history = std::move(history);
  // A wall contact: the force and torque on i; an open contact forgets its history (§2.6).
  auto wall_contact = [&](std::size_t i, double overlap, const Vec3& normal, ContactHistory& h) {
    if (!(overlap > 0)) {
      h = ContactHistory{};
      return;
    }
    const double arm_i = arm(i, overlap);
    const ContactOutput o =
        evaluate(law, wall, p, i, normal, overlap, nullptr, nullptr, 0, infinite, dt, h, arm_i, 0);
    p.force[i] += o.normal_force + o.tangential_force;
    p.torque[i] += arm_i * normal.cross(o.tangential_force) + o.rolling_torque_i;
    rolling_resistance[i] += o.rolling_resistance_Nm;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = p.position[i];
    if (box.floor)  // the plane z = floor_height, normal -e_z towards it (boundary/walls.hpp)
      wall_contact(i, FloorWall::of(box).overlap(x, p.radius[i]), FloorWall::normal(), state.floor_history[i]);
    if (box.cylinder())  // the wall r = R_c about the z axis, normal e_r towards it
      wall_contact(i, CylinderWall::of(box).overlap(x, p.radius[i]), CylinderWall::normal(x),
                   state.cylinder_history[i]);
    if (rolling_resistance[i] != 0) {  // model A only: the law gave each contact's mu_r F_cn
      const PlainVec3 torque(p.torque[i]);
      p.torque[i] = (torque + rolling_torque_on_particle(rolling_resistance[i], PlainVec3(p.angular_velocity[i]),
                                                         torque, p.inertia[i], dt))
                        .eigen();
    }
  }

  // 3. Second half kick with the new forces.
  for (std::size_t i = 0; i < n; ++i) {
    p.velocity[i] += (half / p.mass[i]) * p.force[i];
    p.angular_velocity[i] += (half / p.inertia[i]) * p.torque[i];
  }
}

}  // namespace

ReferenceState reference_state_of(const System& system) {
  ReferenceState st;
  st.particles = system.particles();
  const NeighborList& nl = system.neighbors();
  const PairForces& pf = system.pair_forces();
  for (std::size_t i = 0; i + 1 < nl.row_start.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      if (k >= pf.in_contact.size() || !pf.in_contact[k]) continue;
      const std::uint32_t j = nl.partner[k];
      if (j < i) throw std::logic_error("reference_state_of: a listed pair (i, j) with j < i");
      st.pair_history[{static_cast<std::uint32_t>(i), j}] = nl.history.get(k);
    }
  const WallContacts& wc = system.wall_contacts();
  for (std::size_t i = 0; i < wc.history[WallContacts::Floor].size(); ++i) {
    st.floor_history.push_back(wc.history[WallContacts::Floor].get(i));
    st.cylinder_history.push_back(wc.history[WallContacts::Cylinder].get(i));
  }
  return st;
}

void reference_step(ReferenceState& state, const SystemSettings& s) {
  const std::size_t n = state.particles.size();
  state.floor_history.resize(n);
  state.cylinder_history.resize(n);
  // The registered laws of the scene through their type-erased form (law/registry.hpp): any combination, and
  // the same arithmetic as the compiled laws.
  step_with(generic_law(s.contact), state, s);
}

}  // namespace dem
