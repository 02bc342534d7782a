# The study: every case of the paper as overrides of a base scene (study/scenes/*.yaml), and profiles that
# scale sizes and counts (never physics) for everyday use. Validated against study/config.schema.yaml.
#
# How N is chosen: within a profile, every cylinder case keeps the fill height of that profile's base case,
# so N grows as D^2:  N = fill_height_d * 0.9 * (D/d)^2, the number of spheres of diameter d that fill a
# cylinder of diameter D to fill_height_d diameters at a packing fraction of 0.6 (0.9 = 1.5 * 0.6).
# The deep case fills the base diameter to deep_fill_height_d. The periodic box is filled to the same
# height as the base case over its own area. The paper's Table 1 basic value (45,000 at D = 20 d) fixes
# the paper profile's fill height: 45000 / (0.9 * 20^2) = 125 d. A profile may give deep_particles to fix
# the deep fill's N directly (the paper profile does: Table 1's largest N, 80,000).

profile: quick            # which profile runs; override with: snakemake --config profile=paper

particle_diameter_m: 2.0e-3   # d, the unit of the _d keys: must be the scenes' particles.diameter (checked)

profiles:
  paper:
    description: "Table 1 of the paper: D = 8-24 d, N up to 80,000, four repeats per case"
    repeats: 4
    base_diameter_d: 20
    diameters_d: [8, 12, 16, 20, 24]
    frictions: [0.25, 0.3, 0.4, 0.5]
    fill_height_d: 125
    deep_fill_height_d: 222     # about 80,000 spheres at D = 20 d ...
    deep_particles: 80000       # ... exactly Table 1's largest N (overrides the fill-height rule)
    periodic_box_d: 10          # the hydrostatic check needs the full height, not the width: 10 d keeps
                                # 125 d of depth at a quarter of 20 d's spheres (docs/reproduction.md)
    batches: 9
    deep_batches: 16
    settle_max_time_s: 2.0
  quick:
    description: "the same cases scaled down: D = 6-12 d, fill 40 d (deep 80 d), three repeats; about 4 minutes on 2 cores with AVX-512 (2026-12-24), longer on older machines"
    repeats: 3                  # three, not two: with two the repeats' 95 % intervals take t = 12.7 (4.3 with
                                # three), and a third repeat gives the scatter a second degree of freedom. Not
                                # resolved in the records: 136 of 544 case-summary values with two, 112 with
                                # three (most of the rest: k(s) decays the 40 d fills do not resolve;
                                # study/scripts/resolved_counts.py reproduction/quick --by-path). The
                                # pipeline took 2 min 44 s with two, 3 min 32 s with three (AVX-512, 2026-12-24)
    base_diameter_d: 8
    diameters_d: [6, 8, 10, 12]
    frictions: [0.25, 0.3, 0.4, 0.5]
    fill_height_d: 40
    deep_fill_height_d: 80
    periodic_box_d: 8
    batches: 8
    deep_batches: 12
    settle_max_time_s: 1.0
  ci:
    description: "a few minutes for the test suite: D = 6 and 8 d, fill 20 d, two repeats (repeat-level errors need two)"
    repeats: 2
    base_diameter_d: 6
    diameters_d: [6, 8]
    frictions: [0.3, 0.5]
    fill_height_d: 20
    deep_fill_height_d: 30
    periodic_box_d: 6
    batches: 5
    deep_batches: 6
    settle_max_time_s: 0.6

seeds: [11, 12, 13, 14]    # repeat r of every case uses seeds[r]; the paper uses four

# Slab height of the stress profiles, in d (3 d is the paper's): the fits, the figures and Table 1 use it. The
# runs measure their final profile at their scenes' own measure.slab_height (3 d); at another height here, each
# run's copy is re-profiled at it (rule reslab, dem profile --slab-height; the trade's fits likewise) and read
# instead, so changing it re-profiles and refits only, simulating nothing again. The trade's slab_height_d knob
# below compares other heights in the same way (dem profile on copies of the reference runs).
slab_height_d: 3

threads_per_run: 1         # runs are independent: Snakemake runs one per core

# The speed-accuracy trade (issue #6; study/rules/trade.smk): one small case, the reference settings of the
# base scene, and one knob at a time moved away from them. Every trade case runs the reference's repeats
# (seeds[0:repeats] above); its error in an output is |mean - reference mean| / (sd of the reference's
# repeats), and a shortcut is "safe" for that output when the error is below safe_sigma.
# Knobs (the values are what the knob is set to, each other than the reference's, which is refused: a knob at
# the reference is the reference again; the reference value is the base scene's, slab_height_d's the study's):
#   dt_over_rayleigh       time.step = value x T_R (T_R from the material, src/dem/law/scales.cpp), with
#                          time.allow_unstable: true so that the engine runs any step and its blow-up
#                          detector decides; a run that blows up is recorded as "unstable"
#   youngs_modulus_Pa      E of particles and walls; dt stays the reference's fraction of T_R(E), and the
#                          damping time A scales as E^(-2/5) so that the restitution coefficient is kept
#   settle_kinetic_energy  feeding.settle.kinetic_energy (per particle, in m g d)
#   settle_max_time_s      feeding.settle.max_time
#   fill_height_d          the column height (N as in the study: 0.9 (D/d)^2 fill_height_d)
#   rolling_friction_m     mu_r of particles and walls (3 um reference, 6 um reading of docs/physics.md 2.5)
#   damping_prefactor      p of the viscoelastic law (1.5 Brilliantov reference, 1 Poeschel-Schwager)
#   slab_height_d          no new run: dem profile --slab-height on copies of the reference runs
#   assignment             no new run: janssen-fit --assignment on the reference runs (branch reference)
#   repeats                no new run: the first r of the reference repeats
trade:
  safe_sigma: 2.0
  profiles:
    paper:
      diameter_d: 12
      fill_height_d: 60
      batches: 9
      settle_max_time_s: 2.0
      repeats: 4
      knobs:
        dt_over_rayleigh: [0.05, 0.1, 0.3, 0.4, 0.6, 0.8, 1.0, 1.5]
        youngs_modulus_Pa: [1.0e+6, 1.0e+8]
        settle_kinetic_energy: [1.0e-3, 1.0e-2]
        settle_max_time_s: [0.5, 1.0]
        fill_height_d: [30, 90]
        rolling_friction_m: [6.0e-6]
        damping_prefactor: [1.0]
        slab_height_d: [1, 2]
        assignment: [centre]
        repeats: [1, 2, 3]
    quick:
      diameter_d: 6
      fill_height_d: 30
      batches: 8
      settle_max_time_s: 1.0
      repeats: 3
      knobs:
        dt_over_rayleigh: [0.1, 0.4, 0.8, 1.2]
        youngs_modulus_Pa: [1.0e+6, 1.0e+8]
        settle_kinetic_energy: [1.0e-2]
        settle_max_time_s: [0.3]
        fill_height_d: [16]     # 15 d keeps 4 slabs of 3 d deeper than 2 d at its nominal surface: refused
        rolling_friction_m: [6.0e-6]
        damping_prefactor: [1.0]
        slab_height_d: [1, 2]
        assignment: [centre]
        repeats: [1, 2]
    ci:
      diameter_d: 6
      fill_height_d: 20
      batches: 5
      settle_max_time_s: 0.6
      repeats: 2
      knobs:
        dt_over_rayleigh: [0.4]
        slab_height_d: [2]
