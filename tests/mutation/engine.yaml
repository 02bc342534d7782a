# The engine-physics audit (docs/physics.md §13, "Fifth round"): one-edit mutants of the contact scales, the
# integrator's energies, gravity, the walls, the Love-Weber slabs, the bottom stress, the settling criterion
# and the insertion, each with the targets to rebuild and the tests that must kill it (ctest -R). Replayed by
# tests/mutation/run.py (its docstring gives the keys). Only .cpp files are mutated: a header would rebuild
# most of the engine for one mutant.
audit: engine
mutants:
  - id: E01
    file: src/dem/protocol/settling.cpp
    original: 'steady = hi - lo <= c.force_tolerance * std::abs(mean);'
    replacement: 'steady = hi - lo < c.force_tolerance * std::abs(mean);'
    build: [protocol_physics_tests]
    ctest: 'Settling\.AFloorForceRangeOfExactlyTheToleranceIsSteady'
    why: '`<` for `<=`: a floor-force range of exactly the tolerance counted as unsteady (the criterion says "at most")'
  - id: E02
    file: src/dem/protocol/settling.cpp
    original: 'const bool supported = supported_force_N >= kSupportedWeightFraction * weight_N &&'
    replacement: 'const bool supported ='
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheFloorAndWallMustCarryHalfTheWeightWhateverTheBatchsSupport'
    why: 'a dropped condition: the floor and wall need not carry half the weight'
  - id: E03
    file: src/dem/protocol/settling.cpp
    original: 'energy_per_mgd < c.kinetic_energy_per_mgd && steady'
    replacement: 'steady'
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheCriterionNeedsLittleKineticEnergyAndASteadyFloorForce'
    why: 'a dropped condition: the criterion without its kinetic-energy bound'
  - id: E04
    file: src/dem/protocol/settling.cpp
    original: 'f += p.force[i].z() - p.mass[i] * g_z;'
    replacement: 'f += p.force[i].z();'
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheBatchsSupportIsTheForceOnItsOwnParticles'
    why: 'a dropped term: the batch support counts the particles'' weight as support'
  - id: E05
    file: src/dem/protocol/settling.cpp
    original: 'd * d * d * g * d;  // m g d'
    replacement: 'd * d * d * g;  // m g d'
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheKineticEnergyPerMgdCountsTheSpin'
    why: 'the energy unit m g instead of m g d (a dropped factor d)'
  - id: E06
    file: src/dem/observe/measure.cpp
    original: 'return r * r * u - u * u * u / 3.0;'
    replacement: 'return r * r * u - u * u * u / 2.0;'
    build: [dem_unit_tests]
    ctest: 'PackingStructure\.'
    why: 'the spherical cap''s volume wrong: the packing fraction of a lattice is not pi/6'
  - id: E07
    file: src/dem/observe/measure.cpp
    original: '    const double v = area * h;'
    replacement: '    const double v = 2 * area * h;'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.'
    why: 'a factor 2 in the slab volume halves every stress'
  - id: E08
    file: src/dem/observe/measure.cpp
    original: 'add_spread(c.force * (xi - xj).transpose(), xj, xi, c.point);'
    replacement: 'add_spread(c.force * (0.5 * (xi - xj)).transpose(), xj, xi, c.point);'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.BranchSlabsSumToTheVirial'
    why: 'the branch vector halved'
  - id: E09
    file: src/dem/observe/measure.cpp
    original: 'const long kj = slab_of(xj_own.z());'
    replacement: 'const long kj = slab_of(c.point.z());'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.TheCentreRuleFiles'
    why: 'the centre rule files j''s half by the contact point''s slab, not j''s centre (survived TheCentreRuleFilesEachHalfInItsOwnCentresSlab, whose j centre shares the contact point''s slab; killed by the test written for it, TheCentreRuleFilesTheSecondSpheresHalfInItsOwnCentresSlab)'
  - id: E10
    file: src/dem/observe/measure.cpp
    original: 'prof.k_wall.push_back(ratio(pw, sym(2, 2)));'
    replacement: 'prof.k_wall.push_back(ratio(pw, a.rr / v));'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.KWallIsTheWallPressureOverTheVerticalStressNotTheRadial'
    why: 'k_wall over sigma_rr instead of sigma_zz'
  - id: E11
    file: src/dem/observe/measure.cpp
    original: '    const long k = static_cast<long>(std::floor(z / h));'
    replacement: '    const long k = static_cast<long>(std::floor(z / h)) + 1;'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.'
    why: 'the slab index one slab off'
  - id: E12
    file: src/dem/observe/measure.cpp
    original: 'prof.mobilisation.push_back(ratio(tw, mu_w * pw));'
    replacement: 'prof.mobilisation.push_back(ratio(tw, pw));'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.CylindricalComponentsAndTheWallRowOfASlab'
    why: 'a dropped factor: the mobilisation without mu_w'
  - id: E13
    file: src/dem/observe/measure.cpp
    original: 'b.floor_force_z_N += wc.force[WallContacts::Floor][i].z();'
    replacement: 'b.floor_force_z_N += wc.normal_N[WallContacts::Floor][i];'
    build: [protocol_physics_tests]
    ctest: 'Settling\.'
    why: 'the floor force summed as |F_n| instead of F_z'
    equivalent: 'the floor''s normal is -e_z exactly, so the tangential slip, history and force have a z component of exactly 0 and F_z = |F_n| bit for bit (docs/physics.md §13, fifth round)'
  - id: E14
    file: src/dem/law/scales.cpp
    original: '(0.1631 * material.poisson_ratio + 0.8766)'
    replacement: '(0.8766 * material.poisson_ratio + 0.1631)'
    build: [dem_program_tests]
    ctest: 'DemCheck\.JsonGivesTheRayleighTime'
    why: 'the Rayleigh time''s two coefficients swapped'
  - id: E15
    file: src/dem/law/scales.cpp
    original: 'return 2.0 / (omega * (std::sqrt(1.0 + zeta * zeta) + zeta)); }'
    replacement: 'return 2.0 / (omega * (std::sqrt(1.0 + zeta * zeta) - zeta)); }'
    build: [dem_unit_tests]
    ctest: 'Scene\.StabilityLimitCountsTheDamping'
    why: 'a sign: the damped stability bound with -zeta (damping would allow a longer step)'
  - id: E16
    file: src/dem/law/scales.cpp
    original: 'contact_scales(pp, radius / 2, mass / 2,'
    replacement: 'contact_scales(pp, radius, mass / 2,'
    build: [dem_unit_tests]
    ctest: 'Scene\.StabilityLimit'
    why: 'R for R*: the pair''s stability bound with the sphere''s radius'
  - id: E17
    file: src/dem/law/scales.cpp
    original: 's.tangential_damping_ratio = std::sqrt(kStickingSlipMassFactor) * tangential->mode_damping_ratio();'
    replacement: 's.tangential_damping_ratio = tangential->mode_damping_ratio();'
    build: [dem_unit_tests]
    ctest: 'Scene\.StabilityLimit'
    why: 'a dropped factor: the sticking mode''s damping ratio without sqrt(3.5)'
  - id: E18
    file: src/dem/step/system.cpp
    original: 'e.radius_eff_m = e.radius_m * e.radius_m / e.reach_m;'
    replacement: 'e.radius_eff_m = e.radius_m;'
    build: [dem_physics_tests]
    ctest: 'V1_ElasticCollision\.ContactTimeAndEnergy'
    why: 'R for R* in the equal-sphere fast path'
  - id: E19
    file: src/dem/step/system.cpp
    original: 'e.mass_eff_kg = reduced(e.mass_kg, e.mass_kg);'
    replacement: 'e.mass_eff_kg = e.mass_kg;'
    build: [dem_physics_tests]
    ctest: 'RestitutionLaw\.HeadOnRestitutionIsTheScenesAtAnySpeed'
    why: 'm for m* in the equal-sphere fast path (m* enters only the restitution law and the tangential damping: the Hertz and Kuwabara-Kono collisions of V1, V2 do not see it)'
  - id: E20
    file: src/dem/step/system.cpp
    original: 'return 0.4 * k_hertz * (overlap * overlap * std::sqrt(overlap));'
    replacement: 'return 0.5 * k_hertz * (overlap * overlap * std::sqrt(overlap));'
    build: [dem_physics_tests]
    ctest: 'Conservation\.EnergyWithoutDissipation|V1_ElasticCollision\.ContactTimeAndEnergy'
    why: 'the Hertz energy (2/5) k delta^(5/2) with 1/2'
  - id: E21
    file: src/dem/step/system.cpp
    original: 'e += 0.5 * particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();'
    replacement: 'e += particles_.inertia[i] * particles_.angular_velocity[i].squaredNorm();'
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheKineticEnergyPerMgdCountsTheSpin'
    why: 'a factor 2 in the rotational kinetic energy'
  - id: E22
    file: src/dem/step/forces.cpp
    original: 'batch.radius_eff[l] = ri * rj / reach;'
    replacement: 'batch.radius_eff[l] = ri;'
    build: [dem_physics_tests]
    ctest: 'V1_ElasticCollision\.UnequalSpheresUseThePairsReducedRadiusAndMass'
    why: 'R for R* for unequal spheres'
  - id: E23
    file: src/dem/step/forces.cpp
    original: 'batch.mass_eff[l] = reduced(p.mass[i], p.mass[j]);'
    replacement: 'batch.mass_eff[l] = p.mass[i];'
    build: [dem_physics_tests]
    ctest: 'V1_ElasticCollision\.UnequalSpheresUseThePairsReducedRadiusAndMass|RestitutionLaw\.UnequalSpheresUseThePairsReducedMass'
    why: 'm for m* for unequal spheres'
  - id: E24
    file: src/dem/step/forces.cpp
    original: 'walls.mass_eff[l] = p.mass[i];'
    replacement: 'walls.mass_eff[l] = 0.5 * p.mass[i];'
    build: [dem_physics_tests]
    ctest: 'RestitutionLaw\.HeadOnRestitutionIsTheScenesAtAnySpeed|V3_WallImpact\.'
    why: 'a wall contact''s m* = m_i/2 (the wall taken as a sphere of the same mass)'
  - id: E25
    file: src/dem/step/forces.cpp
    original: 'walls.sqrt_radius_eff[l] = std::sqrt(ri);'
    replacement: 'walls.sqrt_radius_eff[l] = std::sqrt(0.5 * ri);'
    build: [dem_physics_tests]
    ctest: 'V3_WallImpact\.|V4_StaticOverlap\.'
    why: 'a wall contact''s R* = R_i/2 in the Hertz stiffness'
  - id: E26
    file: src/dem/step/forces.cpp
    original: '      p.force[i] = p.mass[i] * g;'
    replacement: '      p.force[i] = 0.5 * p.mass[i] * g;'
    build: [dem_physics_tests]
    ctest: 'IntegrationOrder\.FreeFallIsExactForAConstantForce|V4_StaticOverlap\.'
    why: 'gravity halved'
  - id: E27
    file: src/dem/step/forces.cpp
    original: 'walls.radius_i[l] = half_overlap_arm_ ? ri - 0.5 * overlap : ri;'
    replacement: 'walls.radius_i[l] = half_overlap_arm_ ? ri - 0.5 * overlap : 0.5 * ri;'
    build: [dem_physics_tests]
    ctest: 'V7_SlideToRoll\.'
    why: 'a wall contact''s lever arm halved (the torque R x F)'
  - id: E28
    file: src/dem/protocol/insertion.cpp
    original: 'const double reach = box.cylinder_radius_m - r;'
    replacement: 'const double reach = box.cylinder_radius_m;'
    build: [protocol_physics_tests]
    ctest: 'Insertion\.BatchDoesNotOverlapAndLiesInsideTheCylinder|InsertionDraws\.CylinderCentresAreUniformInTheAccessibleDisc'
    why: 'the insertion disc of radius R_c instead of R_c - r'
  - id: E29
    file: src/dem/protocol/insertion.cpp
    original: 'if (sep.squaredNorm() < reach * reach) {'
    replacement: 'if (sep.squaredNorm() < 0.25 * reach * reach) {'
    build: [protocol_physics_tests]
    ctest: 'Insertion\.BatchDoesNotOverlapAndLiesInsideTheCylinder|InsertionProperties\.'
    why: 'overlaps accepted up to half the sum of the radii'
  - id: E30
    file: src/dem/protocol/insertion.cpp
    original: 'x.z() = base + r + (height - 2 * r) * gsl_rng_uniform(rng);'
    replacement: 'x.z() = base + (height - 2 * r) * gsl_rng_uniform(rng);'
    build: [protocol_physics_tests]
    ctest: 'InsertionProperties\.|InsertionDraws\.CylinderCentres'
    why: 'a dropped term: the centres'' heights without their own radius (a sphere may overlap the pile)'
