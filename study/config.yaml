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

particle_diameter_m: 2.0e-3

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
    periodic_box_d: 20
    batches: 9
    deep_batches: 16
    settle_max_time_s: 2.0
  quick:
    description: "the same cases scaled down: D = 6-12 d, fill 40 d (deep 80 d), two repeats; about 15 minutes on 2 cores"
    repeats: 2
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
    description: "a few minutes for the test suite: D = 6 and 8 d, fill 20 d, one repeat"
    repeats: 1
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

# Slab heights (in d) for which dem profile recomputes the final packings' profiles (3 d is the paper's).
slab_heights_d: [3]

threads_per_run: 1         # runs are independent: Snakemake runs one per core
