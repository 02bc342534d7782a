$schema: "http://json-schema.org/draft-07/schema#"
description: study/config.yaml of the Janssen silo study
type: object
required: [profile, particle_diameter_m, profiles, seeds, slab_height_d, threads_per_run, trade]
additionalProperties: false
properties:
  profile: {type: string}
  particle_diameter_m: {type: number, exclusiveMinimum: 0}
  seeds:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: integer, minimum: 1, maximum: 4294967295}   # the seeds dem accepts (docs/scene.md, seed)
  slab_height_d: {type: number, exclusiveMinimum: 0, description: "slab height of the profiles, in d"}
  threads_per_run: {type: integer, minimum: 1}
  results_dir: {type: string, description: "where results/<profile>/ goes (default results)"}
  build_dir: {type: string, description: "CMake build directory of the programs (default build)"}
  source_version: {type: string, description: "the version the paper prints, instead of git describe's (tests/pipeline/ci_profile.sh gives its snapshot the tree's version when it took it)"}
  profiles:
    type: object
    minProperties: 1
    additionalProperties:
      type: object
      additionalProperties: false
      required: [description, repeats, base_diameter_d, diameters_d, frictions, fill_height_d,
                 deep_fill_height_d, periodic_box_d, batches, deep_batches, settle_max_time_s]
      properties:
        description: {type: string}
        repeats: {type: integer, minimum: 1}
        base_diameter_d: {type: number, exclusiveMinimum: 1}
        diameters_d:
          type: array
          minItems: 2
          description: "the diameter series, two cases at least, each D once: the trends against D are straight lines through them (docs/fit.md, Trends)"
          uniqueItems: true
          items: {type: number, exclusiveMinimum: 1}
        frictions:
          # Particle and wall friction of the friction series. Above 0: the fitter's Janssen k = D/(4 mu_w lambda)
          # and the trends against 1/mu_w need a wall friction (janssen-fit refuses a run with mu_w = 0), so a
          # frictionless case is refused here, before any simulation, not after the runs.
          type: array
          minItems: 2
          uniqueItems: true
          description: "the friction series, the base friction among them, two cases at least, each mu once: the trends against 1/mu_w are straight lines through them (docs/fit.md, Trends)"
          items: {type: number, exclusiveMinimum: 0}
        fill_height_d: {type: number, exclusiveMinimum: 0}
        deep_fill_height_d: {type: number, exclusiveMinimum: 0}
        deep_particles: {type: integer, minimum: 1}
        periodic_box_d:
          # The engine's minimum image needs sides above 2 (d_max + skin) = 2.4 d for the scenes' equal spheres and
          # default skin (0.2 d; docs/scene.md container.box); dem check, run on every case's scene before any
          # job, is the authority where the scenes differ.
          {type: number, exclusiveMinimum: 2.4}
        batches: {type: integer, minimum: 5, description: "one point a batch in the fit of the bottom stress against the fill height: at least janssen-fit's --min-points (5, default_min_points in src/fit/case_analysis.hpp)"}
        deep_batches: {type: integer, minimum: 5, description: "one point a batch in the fit of the bottom stress against the fill height: at least janssen-fit's --min-points (5, default_min_points in src/fit/case_analysis.hpp)"}
        settle_max_time_s: {type: number, exclusiveMinimum: 0}
  trade:
    description: "the speed-accuracy trade (study/rules/trade.smk): a reference case per profile and its knobs"
    type: object
    additionalProperties: false
    required: [safe_sigma, profiles]
    properties:
      safe_sigma: {type: number, exclusiveMinimum: 0, description: "safe when |mean - reference| < safe_sigma x repeat sd"}
      profiles:
        type: object
        minProperties: 1
        additionalProperties:
          type: object
          additionalProperties: false
          required: [diameter_d, fill_height_d, batches, settle_max_time_s, repeats, knobs]
          properties:
            diameter_d: {type: number, exclusiveMinimum: 1}
            fill_height_d: {type: number, exclusiveMinimum: 0}
            batches: {type: integer, minimum: 5, description: "one point a batch in the fit of the bottom stress against the fill height: at least janssen-fit's --min-points (5, default_min_points in src/fit/case_analysis.hpp)"}
            settle_max_time_s: {type: number, exclusiveMinimum: 0}
            repeats: {type: integer, minimum: 2, description: "at least two: the error is in units of their scatter"}
            knobs:
              type: object
              minProperties: 1
              additionalProperties: false
              properties:
                dt_over_rayleigh: {$ref: "#/definitions/positive_list"}
                youngs_modulus_Pa: {$ref: "#/definitions/positive_list"}
                settle_kinetic_energy: {$ref: "#/definitions/positive_list"}
                settle_max_time_s: {$ref: "#/definitions/positive_list"}
                fill_height_d: {$ref: "#/definitions/positive_list"}
                rolling_friction_m:
                  type: array
                  minItems: 1
                  uniqueItems: true
                  items: {type: number, minimum: 0}
                damping_prefactor: {$ref: "#/definitions/positive_list"}
                slab_height_d: {$ref: "#/definitions/positive_list"}
                assignment:
                  type: array
                  minItems: 1
                  uniqueItems: true
                  items: {enum: [centre, branch]}
                repeats:
                  type: array
                  minItems: 1
                  uniqueItems: true
                  items: {type: integer, minimum: 1}
definitions:
  positive_list:
    type: array
    minItems: 1
    uniqueItems: true
    items: {type: number, exclusiveMinimum: 0}
