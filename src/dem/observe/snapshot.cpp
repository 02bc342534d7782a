#include "observe/snapshot.hpp"

#include <stdexcept>

#include "boundary/walls.hpp"
#include "step/system.hpp"

namespace dem {

Snapshot take_snapshot(const System& s) {
  // After a renumbering or a restore the per-pair results belong to no evaluation yet (and during
  // System::advance only its last step writes them): a snapshot then would silently miss contacts.
  if (!s.contact_details_current())
    throw std::logic_error("take_snapshot: the per-contact results are not those of the current state; "
                           "evaluate the forces first (System::prepare or a step)");
  Snapshot snap;
  snap.container = s.container();
  snap.wall_friction = s.settings().wall_material.sliding_friction;
  const Particles& p = s.particles();
  snap.position = p.position;
  snap.radius = p.radius;
  const NeighborList& nl = s.neighbors();
  const PairForces& pf = s.pair_forces();
  const WallContacts& wc = s.wall_contacts();
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      if (!pf.in_contact[k]) continue;
      const std::uint32_t j = nl.partner[k];
      const Vec3 d = s.container().minimum_image(p.position[j] - p.position[i]);
      const double dist = d.norm();
      ContactRecord c;
      c.i = static_cast<std::int64_t>(i);
      c.j = j;
      c.normal = d / dist;
      c.overlap_m = p.radius[i] + p.radius[j] - dist;
      c.point = p.position[i] + (p.radius[i] - 0.5 * c.overlap_m) * c.normal;
      c.force = pf.force_on_i[k];
      c.tangential = pf.tangential_on_i[k];
      c.normal_force_N = pf.normal_N[k];
      c.sliding = pf.sliding[k] != 0;
      snap.contacts.push_back(c);
    }
    for (int w = 0; w < WallContacts::Count; ++w) {
      const double overlap = wc.overlap_m[w][i];
      if (overlap <= 0) continue;
      const Vec3& x = p.position[i];
      ContactRecord c;
      c.i = static_cast<std::int64_t>(i);
      c.j = w == WallContacts::Floor ? ContactRecord::kFloor : ContactRecord::kSideWall;
      c.normal = w == WallContacts::Floor ? FloorWall::normal() : CylinderWall::normal(x);
      c.overlap_m = overlap;
      c.point = wall_contact_point(x, p.radius[i], overlap, c.normal);  // on the wall's surface
      c.force = wc.force[w][i];
      c.tangential = wc.tangential[w][i];
      c.normal_force_N = wc.normal_N[w][i];
      c.sliding = wc.sliding[w][i] != 0;
      snap.contacts.push_back(c);
    }
  }
  return snap;
}

}  // namespace dem
