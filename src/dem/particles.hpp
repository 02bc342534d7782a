// Particle state: contiguous arrays indexed by particle (structure of arrays). Spheres only.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "types.hpp"

namespace dem {

struct Particles {
  std::vector<Vec3> position;          // m
  std::vector<Vec3> velocity;          // m/s
  std::vector<Vec3> angular_velocity;  // rad/s
  std::vector<Vec3> force;             // N, total force of the current step
  std::vector<Vec3> torque;            // N m
  std::vector<double> radius;          // m
  std::vector<double> mass;            // kg
  std::vector<double> inertia;         // kg m^2, (2/5) m R^2 for a solid sphere

  std::size_t size() const { return position.size(); }

  void reserve(std::size_t n) {
    for (auto* v : {&position, &velocity, &angular_velocity, &force, &torque}) v->reserve(n);
    for (auto* v : {&radius, &mass, &inertia}) v->reserve(n);
  }

  // Appends a solid sphere of the given density (kg/m^3).
  void add(const Vec3& x, const Vec3& v, const Vec3& w, double radius_m, double density_kg_m3) {
    const double m = density_kg_m3 * 4.0 / 3.0 * M_PI * radius_m * radius_m * radius_m;
    position.push_back(x);
    velocity.push_back(v);
    angular_velocity.push_back(w);
    force.push_back(Vec3::Zero());
    torque.push_back(Vec3::Zero());
    radius.push_back(radius_m);
    mass.push_back(m);
    inertia.push_back(0.4 * m * radius_m * radius_m);
  }
};

}  // namespace dem
