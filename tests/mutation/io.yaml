# The input, output and resume audit (docs/physics.md §13, "Sixth round"): one-edit mutants of the scene reader's
# ranges and refusals, the --set overrides, the resume's checks, dem's exit codes and the pipeline's
# configuration check. Replayed by tests/mutation/run.py (its docstring gives the keys).
audit: io
mutants:
  - id: I01
    file: src/dem/scene/scene_reader.cpp
    original: 'NumberRule positive() { return {[](double v) { return v > 0; }'
    replacement: 'NumberRule positive() { return {[](double v) { return v >= 0; }'
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Table/BadScenes\.|Scene\.DocumentedRangesAreTheReadersRanges'
    why: '`>=` for `>`: a positive key accepts 0'
  - id: I02
    file: src/dem/scene/scene_reader.cpp
    original: 'return {[=](double v) { return v > lo && v < hi; }'
    replacement: 'return {[=](double v) { return v > lo && v <= hi; }'
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Table/BadScenes\.|Scene\.DocumentedRangesAreTheReadersRanges'
    why: '`<=` for `<`: the open interval (Poisson''s ratio in (-1, 0.5)) accepts its upper end'
  - id: I03
    file: src/dem/scene/scene_reader.cpp
    original: 'return {[=](double v) { return v > lo && v <= hi; }'
    replacement: 'return {[=](double v) { return v >= lo && v <= hi; }'
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Table/BadScenes\.AreRefusedNamingTheKeyAndWhatWasExpected/insertion_packing_zero|Scene\.DocumentedRangesAreTheReadersRanges'
    why: '`>=` for `>`: the half-open interval (0, 0.5] accepts 0'
  - id: I04
    file: src/dem/scene/scene_reader.cpp
    original: 'if (v < min || v > max) fail(key, yaml_value_text(n), expected);'
    replacement: 'if (v < min) fail(key, yaml_value_text(n), expected);'
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Scene\.EverySeedIsAStreamOfItsOwn|Table/BadScenes\.'
    why: 'an integer''s upper bound dropped'
  - id: I05
    file: src/dem/scene/scene_reader.cpp
    original: 'if (best <= std::max<std::size_t>(2, key.size() / 3)) msg +='
    replacement: 'if (best > std::max<std::size_t>(2, key.size() / 3)) msg +='
    build: [dem_unit_tests]
    ctest: 'Scene\.UnknownKeyListsTheKeysOfItsMap'
    why: 'the "did you mean" suggestion given for far keys and not for near ones'
  - id: I06
    file: src/dem/scene/scene_reader.cpp
    original: 'if (index >= cur.size())'
    replacement: 'if (index > cur.size())'
    build: [dem_unit_tests]
    ctest: 'Scene\.OverridesRefuseAnEmptyKeyPathAndTheIndexJustPastAListsEnd'
    why: '`>` for `>=`: --set with the index one past a list''s end accepted'
  - id: I07
    file: src/dem/scene/scene_reader.cpp
    original: "if (part.empty()) throw SceneError(\"--set '\""
    replacement: "if (false) throw SceneError(\"--set '\""
    build: [dem_unit_tests]
    ctest: 'Scene\.OverridesRefuseAnEmptyKeyPathAndTheIndexJustPastAListsEnd'
    why: 'a dropped refusal: --set with an empty component in its key path (time..step) got no clear message (survived the test until it was given such a path)'
  - id: I08
    file: src/dem/scene/scene_reader.cpp
    original: 'if (!n.IsSequence() || n.size() != 3) fail(key, yaml_value_text(n), expected);'
    replacement: 'if (!n.IsSequence() || n.size() < 3) fail(key, yaml_value_text(n), expected);'
    build: [dem_unit_tests]
    ctest: 'Scene\.AVectorOfFourNumbersIsRefused'
    why: 'a vector of four numbers read as its first three'
  - id: I09
    file: src/dem/scene/scene.cpp
    original: 'if (d <= 2 * max_radius)'
    replacement: 'if (d < 2 * max_radius)'
    build: [dem_unit_tests]
    ctest: 'Scene\.ACylinderExactlyAsWideAsTheLargestParticleIsRefused'
    why: '`<` for `<=`: a cylinder exactly as wide as the largest sphere accepted'
  - id: I10
    file: src/dem/scene/scene.cpp
    original: 'if (s.max_time_s < s.min_time_s)'
    replacement: 'if (s.max_time_s < 0.0)'
    build: [bad_scene_tests]
    ctest: 'Table/BadScenes\.AreRefusedNamingTheKeyAndWhatWasExpected/settle_times_conflict'
    why: 'the settle times'' conflict (max_time below min_time) not seen'
  - id: I11
    file: src/dem/scene/scene.cpp
    original: 'if (f.has("particles") && f.has("fill_height"))'
    replacement: 'if (false)'
    build: [bad_scene_tests]
    ctest: 'Table/BadScenes\.AreRefusedNamingTheKeyAndWhatWasExpected/particles_and_fill_height'
    why: 'feeding.particles beside feeding.fill_height accepted'
  - id: I12
    file: src/dem/scene/scene.cpp
    original: 'root.integer("seed", 1, 1, kMaxSeed)'
    replacement: 'root.integer("seed", 1, 0, kMaxSeed)'
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Scene\.EverySeedIsAStreamOfItsOwn|Table/BadScenes\.'
    why: 'the seed''s lower bound 0 (GSL''s MT19937 draws seed 0 as its default 4357)'
  - id: I13
    file: src/dem/protocol/feeding.cpp
    original: 'if (*version != kProgramVersion)'
    replacement: 'if (false)'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeOfAnotherEnginesCheckpointIsRefused'
    why: 'the resume''s engine-version check dropped'
  - id: I14
    file: src/dem/protocol/feeding.cpp
    original: 'if (*block != ours)'
    replacement: 'if (false)'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeUnderAnotherSweepBlockIsRefused'
    why: 'the resume''s sweep-block check dropped'
  - id: I15
    file: src/dem/protocol/feeding.cpp
    original: 'if (!changes.empty()) return "it was made with another scene: "'
    replacement: 'if (false) return "it was made with another scene: "'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeWithAnotherSceneIsRefusedAndNamesTheKey'
    why: 'a changed scene value not seen at a resume'
  - id: I16
    file: src/app/dem_main.cpp
    original: "std::cerr << \"dem: simulation failed: \" << e.what() << \"\\n\";\n    return 2;"
    replacement: "std::cerr << \"dem: simulation failed: \" << e.what() << \"\\n\";\n    return 1;"
    build: [dem_program_tests]
    ctest: 'DemProfile\.FailedRunAdvisesASmallerTimeStepNotResume|DemRun\.'
    why: 'dem''s exit 2 for a failed simulation given as 1 (bad input)'
  - id: I17
    file: study/rules/common.smk
    original: 'if P["repeats"] > len(config["seeds"]):'
    replacement: 'if False:'
    build: []
    ctest: '^pipeline_bad_config$'
    why: 'more repeats than seeds run as fewer repeats without a word'
