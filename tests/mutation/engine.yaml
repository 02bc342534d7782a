# The engine-physics audit (docs/physics.md §13, "Fifth round"): one-edit mutants of the contact laws and
# scales, the mixing rules, the integrator's energies, gravity, the walls, the Love-Weber slabs, the snapshot,
# the bottom stress, the settling criterion and the insertion, each with the targets to rebuild and the tests
# that must kill it (ctest -R). Replayed by tests/mutation/run.py (its docstring gives the keys). A header
# mutant rebuilds most of the engine, so one is listed only where the formula lives in the header (E46, E47,
# E48-E55, E58-E62; their cost in docs/physics.md §13).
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
  # Session 29, second round: the integrator's scalar kicks, drift and model A's rolling torque at
  # DEM_SIMD=baseline (the lane kernels replace those loops at avx2 and avx512, chosen at run time, so a mutant
  # there is seen only with `env`), the settling criterion's remaining conditions, the insertion's draws, the
  # cylinder wall's shortcut, and two mutants in law headers (each rebuilds most of the engine: see the cost in
  # docs/physics.md §13).
  - id: E31
    file: src/dem/step/forces.cpp
    original: "      if (drift) {\n        System::half_kick(p, i, half_dt);\n        System::drift_particle(p, i, dt);"
    replacement: "      if (drift) {\n        System::drift_particle(p, i, dt);"
    build: [dem_physics_tests]
    ctest: 'IntegrationOrder\.FreeFallThroughAdvanceIsExactForAConstantForce'
    env: {DEM_SIMD: baseline}
    why: 'the scalar second pass drops the next step''s first half kick before the drift (seen only at DEM_SIMD=baseline; survived IntegrationOrder.*, whose systems step with step() and never take the fold of advance(); killed by the test written for it)'
  - id: E32
    file: src/dem/step/forces.cpp
    original: '        System::drift_particle(p, i, dt);'
    replacement: '        System::drift_particle(p, i, 0.5 * dt);'
    build: [dem_physics_tests]
    ctest: 'IntegrationOrder\.FreeFallThroughAdvanceIsExactForAConstantForce'
    env: {DEM_SIMD: baseline}
    why: 'the scalar drift over half the step (seen only at DEM_SIMD=baseline; survived IntegrationOrder.*, whose systems step with step() and never take the fold of advance(); killed by the test written for it)'
  - id: E33
    file: src/dem/step/forces.cpp
    original: "    for (std::size_t i = from; i < to; ++i) {\n      System::half_kick(p, i, half_dt);"
    replacement: "    for (std::size_t i = from; i < to; ++i) {\n      System::half_kick(p, i, 2 * half_dt);"
    build: [dem_physics_tests]
    ctest: 'IntegrationOrder\.'
    env: {DEM_SIMD: baseline}
    why: 'the scalar second half kick a full kick (seen only at DEM_SIMD=baseline)'
  - id: E34
    file: src/dem/step/forces.cpp
    original: 'p.torque[i] = (torque + rolling_torque_on_particle(resistance'
    replacement: 'p.torque[i] = (torque - rolling_torque_on_particle(resistance'
    build: [dem_physics_tests, dem_unit_tests]
    ctest: 'IntegrationOrder\.ConstantRollingTorque|RollingLimiter|RollingModels|V9|V7_SlideToRoll\.|CylinderWallMechanics\.'
    env: {DEM_SIMD: baseline}
    why: 'a sign: model A''s scalar rolling torque drives the spin instead of resisting it (seen only at DEM_SIMD=baseline)'
  - id: E35
    file: src/dem/step/forces.cpp
    original: 'const double reach = equal.all_equal ? equal.reach_m : ri + radius[j];'
    replacement: 'const double reach = equal.all_equal ? equal.reach_m : ri + ri;'
    build: [dem_physics_tests]
    ctest: 'V1_ElasticCollision\.UnequalSpheresUseThePairsReducedRadiusAndMass'
    env: {DEM_SIMD: baseline}
    why: 'the scalar pair sweep''s contact test with 2 R_i for R_i + R_j among unequal spheres'
  - id: E36
    file: src/dem/step/forces.cpp
    original: 'rho_sq < inner * inner * (1 - 1e-6)'
    replacement: 'rho_sq < inner * inner * (1 + 1e-2)'
    build: [dem_physics_tests]
    ctest: 'CylinderWallMechanics\.'
    why: 'the cylinder''s far-from-the-wall shortcut taken inside 1 % of (R - r)^2 past the wall: overlapping spheres missed'
  - id: E37
    file: src/dem/protocol/settling.cpp
    original: 'return elapsed_s >= c.min_time_s &&'
    replacement: 'return elapsed_s > c.min_time_s &&'
    build: [protocol_physics_tests]
    ctest: 'Settling\.ACheckExactlyAtMinTimeMayAccept'
    why: '`>` for `>=`: a check exactly at min_time refused'
  - id: E38
    file: src/dem/protocol/settling.cpp
    original: "supported_force_N >= kSupportedWeightFraction * weight_N &&\n                         batch_supported_N >= kSupportedWeightFraction * batch_weight_N;"
    replacement: "supported_force_N >= kSupportedWeightFraction * weight_N;"
    build: [protocol_physics_tests]
    ctest: 'Settling\.'
    why: 'a dropped condition: the batch need not carry half its weight on what lies below it'
  - id: E39
    file: src/dem/protocol/settling.cpp
    original: 'const double supported = boundary.floor_force_z_N + boundary.wall_force_z_N;'
    replacement: 'const double supported = boundary.floor_force_z_N;'
    build: [protocol_physics_tests]
    ctest: 'Settling\.ASphereHeldByTheWallsFrictionIsSettled'
    why: 'a dropped term: the wall''s share of the weight not counted as support (a Janssen pile hangs on its wall; survived Settling.*, which feed the criterion its support or settle on the floor; killed by the test written for it)'
  - id: E40
    file: src/dem/protocol/insertion.cpp
    original: 'const double rho = reach * std::sqrt(gsl_rng_uniform(rng));'
    replacement: 'const double rho = reach * gsl_rng_uniform(rng);'
    build: [protocol_physics_tests]
    ctest: 'InsertionDraws\.CylinderCentres'
    why: 'the centres'' radius drawn uniform in rho, not in the disc''s area (crowded at the axis)'
  - id: E41
    file: src/dem/protocol/insertion.cpp
    original: 'const double theta = 2 * M_PI * gsl_rng_uniform(rng);'
    replacement: 'const double theta = M_PI * gsl_rng_uniform(rng);'
    build: [protocol_physics_tests]
    ctest: 'InsertionDraws\.CylinderCentres'
    why: 'the centres'' angle over half a turn: half the disc never filled'
  - id: E42
    file: src/dem/protocol/insertion.cpp
    original: 'const double r = 0.5 * d * (1 + spread * (2 * gsl_rng_uniform(rng) - 1));'
    replacement: 'const double r = 0.5 * d * (1 + spread * gsl_rng_uniform(rng));'
    build: [protocol_physics_tests]
    ctest: 'Insertion\.Polydisperse'
    why: 'the diameters drawn in [d, d (1 + s)] instead of d (1 +- s): the mean diameter moved'
  - id: E43
    file: src/dem/protocol/insertion.cpp
    original: 'const double base = max_particle_top(system) + scene.feeding.insertion_gap_m;'
    replacement: 'const double base = max_particle_top(system);'
    build: [protocol_physics_tests]
    ctest: 'InsertionProperties\.'
    why: 'a dropped term: the batch inserted without the gap above the pile'
  - id: E44
    file: src/dem/protocol/insertion.cpp
    original: 'const double mean_volume = M_PI / 6.0 * d * d * d * (1 + spread * spread);'
    replacement: 'const double mean_volume = M_PI / 6.0 * d * d * d * (1 + 3 * spread * spread);'
    build: [protocol_physics_tests]
    ctest: 'Insertion\.PolydisperseCloudHasTheScenesInsertionPacking|InsertionEdges\.'
    why: 'the mean sphere volume with 3 s^2 for <(1 + s U)^3> = 1 + s^2 (U uniform in [-1, 1]): the cloud too dilute'
  - id: E45
    file: src/dem/protocol/insertion.cpp
    original: 'x = Vec3((gsl_rng_uniform(rng) - 0.5) * box.period_m.x(),'
    replacement: 'x = Vec3(gsl_rng_uniform(rng) * box.period_m.x(),'
    build: [protocol_physics_tests]
    ctest: 'InsertionDraws\.PeriodicBoxCentres'
    why: 'the periodic box''s x drawn over [0, L] instead of [-L/2, L/2]'
  - id: E46
    file: src/dem/law/contact_law.hpp
    original: '    const double limit_N = mu * fn.elastic_N;'
    replacement: '    const double limit_N = 0.5 * mu * fn.elastic_N;'
    build: [dem_unit_tests, dem_physics_tests]
    ctest: 'TangentialLaw\.|V7_SlideToRoll\.|CylinderWallMechanics\.'
    why: 'a header mutant (rebuilds most of the engine): the Mindlin-Deresiewicz Coulomb limit mu F_cn halved'
  - id: E47
    file: src/dem/particles.hpp
    original: 'inertia.push_back(0.4 * m * radius_m * radius_m);'
    replacement: 'inertia.push_back(0.5 * m * radius_m * radius_m);'
    build: [dem_physics_tests]
    ctest: 'V7_SlideToRoll\.|CylinderWallMechanics\.SlidingAroundTheWallStopsSlippingAtFiveSevenths'
    why: 'a header mutant (rebuilds the whole engine): a sphere''s inertia (1/2) m R^2, a cylinder''s, for (2/5) m R^2'
  # Session 31: rules of the fifth round that its description names but does not single out (docs/physics.md
  # §13): the mixing rules of E* and G*, the Hertz constant, the viscoelastic clamp, the restitution law's beta and
  # stiffness, the Mindlin-Deresiewicz history's rescaling, model A's elastic F_cn, the snapshot's contact point
  # and the bottom stress's area. Eight are in law headers (each rebuilds most of the engine: docs/physics.md §13).
  - id: E48
    file: src/dem/law/material.hpp
    original: '  c.effective_modulus_Pa = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus_Pa +'
    replacement: '  c.effective_modulus_Pa = 1.0 / ((1 - a.poisson_ratio) / a.youngs_modulus_Pa +'
    build: [dem_unit_tests]
    ctest: 'MixingRule\.LikeMaterialsGiveTheClosedForms'
    why: 'a header mutant: the effective modulus''s mixing rule with (1 - nu_i) for (1 - nu_i^2)'
  - id: E49
    file: src/dem/law/material.hpp
    original: '      1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_Pa +'
    replacement: '      1.0 / ((2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus_Pa +'
    build: [dem_unit_tests]
    ctest: 'MixingRule\.LikeMaterialsGiveTheClosedForms'
    why: 'a header mutant: the effective shear modulus''s mixing rule without the factor 2 of i''s term (1/G* = 2(2-nu)(1+nu)/E per side)'
  - id: E50
    file: src/dem/law/contact_law.hpp
    original: '  return 4.0 / 3.0 * c.effective_modulus_Pa * sqrt_radius_eff;'
    replacement: '  return 2.0 / 3.0 * c.effective_modulus_Pa * sqrt_radius_eff;'
    build: [dem_unit_tests, dem_physics_tests]
    ctest: 'MixingRule\.LikeMaterialsGiveTheClosedForms|V1_ElasticCollision\.ContactTimeAndEnergy|V4_StaticOverlap\.'
    why: 'a header mutant: the Hertz constant (2/3) E* sqrt(R*) for (4/3) E* sqrt(R*)'
  - id: E51
    file: src/dem/law/contact_law.hpp
    original: '    f.total_N = std::max(0.0, f.elastic_N + k * prefactor * dissipation_time_s * sqrt_delta * overlap_rate);'
    replacement: '    f.total_N = f.elastic_N + k * prefactor * dissipation_time_s * sqrt_delta * overlap_rate;'
    build: [dem_unit_tests, dem_physics_tests]
    ctest: 'NormalLaw\.ViscoelasticForceAndClamp|V2_ViscoelasticCollision\.'
    why: 'a header mutant: a dropped condition, the viscoelastic force not clamped at 0 (separating spheres attract)'
  - id: E52
    file: src/dem/law/contact_law.hpp
    original: '    return std::abs(log_e) / std::sqrt(log_e * log_e + M_PI * M_PI);'
    replacement: '    return std::abs(log_e) / M_PI;'
    build: [dem_unit_tests, dem_physics_tests]
    ctest: 'NormalLaw\.RestitutionModelBeta|RestitutionLaw\.'
    why: 'a header mutant: a dropped term, the restitution law''s beta = |ln e| / pi without ln^2 e under the root'
  - id: E53
    file: src/dem/law/contact_law.hpp
    original: '    const double stiffness = 2.0 * c.effective_modulus_Pa * in.sqrt_radius_eff * sqrt_delta;  // S_n'
    replacement: '    const double stiffness = c.effective_modulus_Pa * in.sqrt_radius_eff * sqrt_delta;  // S_n'
    build: [dem_physics_tests]
    ctest: 'RestitutionLaw\.'
    why: 'a header mutant: the restitution law''s S_n = E* sqrt(R* delta) without its factor 2 (the damping too weak)'
  - id: E54
    file: src/dem/law/contact_law.hpp
    original: '  const PlainVec3 rotated = select(projected_sq > 0, projected * std::sqrt(length_sq / projected_sq), PlainVec3{});'
    replacement: '  const PlainVec3 rotated = select(projected_sq > 0, projected, PlainVec3{});'
    build: [dem_physics_tests]
    ctest: 'HistoryObjectivity\.MindlinDeresiewiczKeepsTheSpringsLengthAndTurnsItWithThePair'
    why: 'a header mutant: the Mindlin-Deresiewicz history projected on the tangent plane without its rescaling (the spring shrinks as the pair turns)'
  - id: E55
    file: src/dem/law/contact_law.hpp
    original: '    return c.rolling_friction_m * fn.elastic_N;'
    replacement: '    return c.rolling_friction_m * fn.total_N;'
    build: [dem_unit_tests]
    ctest: 'RollingLaw\.OwnOmegaGivesEachContactsResistance'
    why: 'a header mutant: model A''s rolling resistance mu_r F_n with the damped force, not the elastic F_cn'
  - id: E56
    file: src/dem/observe/snapshot.cpp
    original: '      c.point = p.position[i] + (p.radius[i] - 0.5 * c.overlap_m) * c.normal;'
    replacement: '      c.point = p.position[i] + p.radius[i] * c.normal;'
    build: [dem_unit_tests]
    ctest: 'LoveWeberStress\.|ParticleStress\.|PackingStructure\.'
    why: 'a dropped term: a pair''s contact point on i''s surface, not half the overlap inside it'
  - id: E57
    file: src/dem/observe/batch_record.cpp
    original: '  r.bottom_stress_Pa = b.floor_force_z_N / system.container().cross_section_m2();'
    replacement: '  r.bottom_stress_Pa = b.floor_force_z_N / (4.0 / M_PI * system.container().cross_section_m2());'
    build: [protocol_physics_tests]
    ctest: 'Settling\.TheRecordedBottomStressIsTheFloorForceOverTheCylindersCrossSection'
    why: 'the bottom stress over D^2, not the cylinder''s cross-section pi D^2 / 4'
  - id: E58
    file: src/dem/law/contact_law.hpp
    original: '(-limit_N * (1.0 - xi * std::sqrt(xi)) * (1.0 / displacement)) * d'
    replacement: '(-limit_N * (1.0 - xi) * (1.0 / displacement)) * d'
    build: [dem_unit_tests]
    ctest: 'TangentialLaw\.'
    why: 'a header mutant: the Mindlin-Deresiewicz sticking force mu F_cn (1 - xi) t_hat, linear in |delta_t|, for mu F_cn (1 - xi^(3/2))'
  - id: E59
    file: src/dem/law/contact_law.hpp
    original: '      const PlainVec3 damped = force - 2.0 * damping_ratio * std::sqrt(in.mass_eff_kg * tangent_stiffness) * slip_t;'
    replacement: '      const PlainVec3 damped = force - damping_ratio * std::sqrt(in.mass_eff_kg * tangent_stiffness) * slip_t;'
    build: [dem_unit_tests]
    ctest: 'TangentialLaw\.DampingForceFollowsTheSpec'
    why: 'a header mutant: the Mindlin-Deresiewicz tangential damping gamma_t sqrt(m* k_t) without its factor 2'
  - id: E60
    file: src/dem/law/contact_law.hpp
    original: '    const double limit_N = c.sliding_friction * std::abs(fn.total_N);'
    replacement: '    const double limit_N = c.sliding_friction * fn.elastic_N;'
    build: [dem_unit_tests]
    ctest: 'TangentialLaw\.DampingForceFollowsTheSpec'
    why: 'a header mutant: the linear spring''s Coulomb cap mu F_cn (Mindlin-Deresiewicz''s) for LIGGGHTS'' mu |F_n| with the damping'
  - id: E61
    file: src/dem/law/contact_law.hpp
    original: '    const double stiffness = 8.0 * c.effective_shear_modulus_Pa * std::sqrt(in.radius_eff_m * in.overlap_m);'
    replacement: '    const double stiffness = 4.0 * c.effective_shear_modulus_Pa * std::sqrt(in.radius_eff_m * in.overlap_m);'
    build: [dem_unit_tests]
    ctest: 'TangentialLaw\.DampingForceFollowsTheSpec'
    why: 'a header mutant: the linear spring''s k_t = 4 G* sqrt(R* delta_n) for Mindlin''s 8 G* sqrt(R* delta_n)'
  - id: E62
    file: src/dem/law/contact_law.hpp
    original: '    const PlainVec3 rolling = scaled - dot(scaled, in.normal) * in.normal;'
    replacement: '    const PlainVec3 rolling = scaled;'
    build: [dem_unit_tests]
    ctest: 'RollingLaw\.RelativeOmegaIsEqualAndOppositeAndIgnoresTorsion'
    why: 'a header mutant: a dropped term, the relative rolling torque keeps its torsion (normal) part'
