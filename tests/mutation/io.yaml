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
  # Session 29, second round: the checkpoint's restore, dem's run file and janssen-fit's exit codes and
  # refusals (the sixth round's io/checkpoint.cpp, io/run_file.cpp, src/fit/main.cpp, src/fit/run_file.cpp).
  - id: I18
    file: src/dem/io/checkpoint.cpp
    original: '  p.angular_velocity = unflatten(read_per_particle(pg, "angular_velocity", 3, n));'
    replacement: '  (void)read_per_particle(pg, "angular_velocity", 3, n);'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the checkpoint''s angular velocities not restored (a resumed pile starts without spin)'
  - id: I19
    file: src/dem/io/checkpoint.cpp
    original: 'for (std::size_t k = 0; k < state.size(); ++k) bytes[k] = static_cast<unsigned char>(state[k]);'
    replacement: '(void)bytes;'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the random generator''s state not restored (the next batches are drawn from the seed again)'
  - id: I20
    file: src/dem/io/checkpoint.cpp
    original: 'system.set_clock(root.attribute_double("time_s"), static_cast<std::uint64_t>(root.attribute_int("steps")));'
    replacement: 'system.set_clock(0.0, static_cast<std::uint64_t>(root.attribute_int("steps")));'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the clock not restored: a resumed run starts again at t = 0'
  - id: I21
    file: src/dem/io/checkpoint.cpp
    original: '  st.batches_done = root.attribute_int("batches_done");'
    replacement: '  st.batches_done = 0;'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the batch counter not restored: a resume pours every batch again onto the pile'
  - id: I22
    file: src/dem/io/checkpoint.cpp
    original: '  st.batches = read_batches(root.open_group("batches"));'
    replacement: '  (void)root;'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the batch table not restored: the resumed run file lists only the batches after the checkpoint'
  - id: I23
    file: src/dem/io/checkpoint.cpp
    original: '  wc.history[WallContacts::Cylinder] = read_histories(wg, "cylinder_history", layout, p.size());'
    replacement: '  (void)wg;'
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'KillAndResume\.|Checkpoint\.|LawState\.BothSlotsSurviveACheckpointRoundTrip'
    why: 'the cylinder wall''s tangential springs not restored (a resume forgets the wall''s friction history)'
  - id: I24
    file: src/dem/io/checkpoint.cpp
    original: '  check_neighbor_rows(rows, partners, n);'
    replacement: ''
    build: [dem_physics_tests, protocol_program_tests]
    ctest: 'Checkpoint\.ADatasetThatDoesNotFitTheParticlesIsRefusedNamingIt'
    why: 'a checkpoint''s neighbour rows unchecked (a self-pair or a row past the particles reaches the neighbour list)'
  - id: I25
    file: src/dem/io/run_file.cpp
    original: "  dem::write_batches(g, rows);\n  file_.flush();"
    replacement: "  dem::write_batches(g, rows);"
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.AKilledRunsPartFileHoldsItsBatchesUpToTheCheckpoint'
    why: '/batches not flushed after a batch: a killed run''s RUN.h5.part without its rows'
  - id: I26
    file: src/dem/io/run_file.cpp
    original: '  if (status == "failed") {'
    replacement: '  if (false) {'
    build: [dem_program_tests]
    ctest: 'DemProfile\.FailedRunAdvisesASmallerTimeStepNotResume'
    why: 'a failed run''s status unread: dem profile advises a resume that repeats the same failure'
  - id: I27
    file: src/dem/io/run_file.cpp
    original: "  if (version != kRunFileSchemaVersion)\n"
    replacement: "  if (false)\n"
    build: [dem_program_tests]
    ctest: 'DemProfile\.ARunFileOfAnotherSchemaVersionIsRefusedNamingIt'
    why: 'a run file of another schema read by dem profile (survived DemProfile.* and KillAndResume.ACheckpointGivenToProfileIsNamedAsOne, where the checkpoint is named before the version is read; killed by the test written for it)'
  - id: I28
    file: src/dem/io/run_file.cpp
    original: '  root.set_attribute("seed", static_cast<std::int64_t>(scene.seed));'
    replacement: ''
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.|Seeds?\.'
    why: 'the seed attribute not written to the run file (docs/run-file.md lists it; janssen-fit requires it)'
  - id: I29
    file: src/fit/main.cpp
    original: "    return exit_bad_input;\n"
    replacement: "    return exit_usage;\n"
    build: [fit_tests]
    ctest: 'ProgramBadInput'
    why: 'janssen-fit''s exit 1 for a bad run file given as 2 (a usage error)'
  - id: I30
    file: src/fit/main.cpp
    original: "    return exit_not_converged;\n"
    replacement: "    return 0;\n"
    build: [fit_tests]
    ctest: 'ProgramCase\.NonConvergenceIsReportedWithExitCode3'
    why: 'janssen-fit''s exit 3 for a fit that did not converge given as 0'
  - id: I31
    file: src/fit/main.cpp
    original: "    return exit_usage;\n  } catch (const OutputError& e) {"
    replacement: "    return exit_bad_input;\n  } catch (const OutputError& e) {"
    build: [fit_tests]
    ctest: 'ProgramCase\.ACaseNameWithASlashIsAUsageError'
    why: 'janssen-fit''s exit 2 for a refused --name given as 1 (bad input; survived ProgramCase''s exit-2 tests, whose options CLI11 refuses while parsing, before this catch; killed by the test written for it)'
  - id: I32
    file: src/fit/run_file.cpp
    original: '  if (status != "finished") {'
    replacement: '  if (false) {'
    build: [fit_tests]
    ctest: 'ProgramBadInput'
    why: 'an unfinished (running or failed) run file fitted as a result'
  - id: I33
    file: src/fit/run_file.cpp
    original: '  if (version != supported_schema_version)'
    replacement: '  if (false)'
    build: [fit_tests]
    ctest: 'ProgramBadInput'
    why: 'a run file of another schema version read as version 1'
  # Session 30: the profile file's writing and the run file's sweep-block attribute (io/run_file.cpp), dem's
  # 128 + signal (protocol/feeding.cpp) and janssen-fit's exit 4 (src/fit/main.cpp): the sixth round's mutants
  # that the lists had left out.
  - id: I34
    file: src/dem/io/run_file.cpp
    original: '  const std::string part = RunFile::partial_path(out_path);'
    replacement: '  const std::string part = out_path;'
    build: [dem, dem_program_tests]
    ctest: 'DemProfile\.|^program_durable_outputs$'
    why: '`dem profile --out` writes OUT under its final name, where a kill leaves it half written (renamed onto itself)'
  - id: I35
    file: src/dem/io/run_file.cpp
    original: "      write_packing_measurements(root, m);\n      root.set_attribute(\"status\", status);\n"
    replacement: "      write_packing_measurements(root, m);\n"
    build: [dem, dem_program_tests]
    ctest: 'DemProfile\.'
    why: 'the in-place profile leaves the run''s status "running" (the copy''s marker) instead of giving back its own'
  - id: I36
    file: src/dem/io/run_file.cpp
    original: "  if (same_file(run_path, out_path))\n    throw h5::Error(\"--out \" + out_path + \" is the run file \""
    replacement: "  if (false)\n    throw h5::Error(\"--out \" + out_path + \" is the run file \""
    build: [dem, dem_program_tests]
    ctest: 'DemProfile\.OutNamingTheRunItselfIsRefused'
    why: '`dem profile RUN --out RUN` replaces the run by its profile'
  - id: I37
    file: src/dem/io/run_file.cpp
    original: '  if (kind == kProfileFileKind) return;'
    replacement: '  if (kind == kRunFileKind) return;'
    build: [dem, dem_program_tests]
    ctest: 'DemProfile\.'
    why: '`dem profile --out` replaces another run''s file and refuses its own earlier profile'
  - id: I38
    file: src/dem/io/run_file.cpp
    original: "  if (!has_kind)\n"
    replacement: "  if (false)\n"
    build: [dem, dem_program_tests]
    ctest: 'DemProfile\.OutNamingAFileDemDidNotWriteIsRefused'
    why: 'an HDF5 file dem did not write refused as "a run file (kind ''run'')", which it is not'
  - id: I39
    file: src/dem/io/run_file.cpp
    original: '  root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles()));'
    replacement: '  root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles() / 2));'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeUnderAnotherSweepBlockIsRefused|^repo\.run_file_doc_matches_dem$'
    why: 'the run file records a sweep block other than the one its forces were summed in'
  - id: I40
    file: src/dem/io/checkpoint.cpp
    original: 'root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles()));'
    replacement: 'root.set_attribute("sweep_block_particles", static_cast<std::int64_t>(sweep_block_particles() / 2));'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeUnderAnotherSweepBlockIsRefused'
    why: 'the checkpoint records another sweep block: every resume refused, or (had the check been the record''s) one continued in another summation order'
  - id: I41
    file: src/dem/protocol/feeding.cpp
    original: '  return 128 + signal;'
    replacement: '  return 128;'
    build: [protocol_physics_tests]
    ctest: 'StopSignals\.'
    why: 'dem''s exit on a signal 128, not 128 + the signal (Snakemake and SLURM read which signal stopped it)'
  - id: I42
    file: src/dem/protocol/feeding.cpp
    original: "      write_final_measurements(out, system, scene);\n    }\n    stop_if_signalled();\n"
    replacement: "      write_final_measurements(out, system, scene);\n    }\n"
    build: [protocol_physics_tests]
    ctest: 'StopSignals\.'
    why: 'a signal during the final measurements lets the run finish with exit 0 (its sender deletes the output it counts incomplete, the checkpoint gone)'
  - id: I43
    file: src/dem/protocol/feeding.cpp
    original: "    sigaction(SIGINT, &action, &old_int_);\n"
    replacement: "\n"
    build: [protocol_physics_tests]
    ctest: 'StopSignals\.'
    why: 'SIGINT (Ctrl-C) not caught: dem dies at once, no "interrupted" file, no exit 130'
  - id: I44
    file: src/fit/main.cpp
    original: "    return exit_output;\n"
    replacement: "    return exit_bad_input;\n"
    build: [fit_tests]
    ctest: 'ProgramStudy\.AFailedOutputLeavesTheOlderSetWhole'
    why: 'janssen-fit''s exit 4 for an output it cannot write given as 1 (bad input)'
  - id: I45
    file: src/fit/main.cpp
    original: '  if (ec) throw OutputError("cannot create output directory "'
    replacement: '  if (ec) throw InputError("cannot create output directory "'
    build: [fit_tests]
    ctest: 'ProgramCase\.AnOutputDirectoryThatCannotBeMadeIsExit4'
    why: 'an output directory that cannot be made reported as bad input (exit 1), not as an output error (exit 4) (survived ProgramCase.* and ProgramStudy.AFailedOutputLeavesTheOlderSetWhole, whose exit 4 is a directory in an output''s place; killed by the test written for it)'
  - id: I46
    file: src/fit/main.cpp
    original: "    if (std::filesystem::is_directory(path, ignored))\n      throw OutputError("
    replacement: "    if (false)\n      throw OutputError("
    build: [fit_tests]
    ctest: 'ProgramStudy\.AFailedOutputLeavesTheOlderSetWhole'
    why: 'a directory in an output''s place found only at its rename, after the others were renamed'
  - id: I47
    file: src/app/dem_main.cpp
    original: '    return app.exit(e) == 0 ? 0 : 1;'
    replacement: '    return app.exit(e) == 0 ? 0 : 2;'
    build: [dem_program_tests]
    ctest: 'DemCheck\.'
    why: 'dem''s exit 1 for a bad option or a missing argument given as 2 (dem''s 2 is a failed simulation)'
  - id: I48
    file: src/app/dem_main.cpp
    original: '    if (*run && threads == 0 && omp_get_max_threads() > max_threads()) {'
    replacement: '    if (false) {'
    build: [dem_program_tests]
    ctest: 'DemCheck\.'
    why: 'the thread bound not applied to OMP_NUM_THREADS under --threads 0 (ten thousand threads queued on the cores)'
  - id: I49
    file: src/app/dem_main.cpp
    original: "  } catch (const h5::Error& e) {\n    std::cerr << \"dem: error: \" << e.what() << \"\\n\";\n    return 1;"
    replacement: "  } catch (const h5::Error& e) {\n    std::cerr << \"dem: error: \" << e.what() << \"\\n\";\n    return 2;"
    build: [dem_program_tests]
    ctest: 'DemProfile\.'
    why: 'dem''s exit 1 for an HDF5 error (a file it cannot read or write) given as 2, a failed simulation, whose advice (a smaller time step) does not apply'
  # Session 31: the sixth round's mutants that docs/physics.md §13 named as not listed (the reader's required key,
  # finiteness, null typo, duplicate keys and quoted numbers; the batch count; the seed in the resolved scene and
  # in the keys a batch depends on; the checkpoint's temporary file and dataset lengths; a finished run's
  # checksums and status at a resume; dem's sample times).
  - id: I50
    file: src/dem/scene/scene.cpp
    original: 'const double d = c.required_number("diameter", positive(), "m");'
    replacement: 'const double d = c.number("diameter", 0.02, positive(), "m");'
    build: [dem_unit_tests]
    ctest: 'Scene\.ErrorsNameTheKeyPath'
    why: 'a required key made optional: a cylinder without container.diameter run at a default diameter'
  - id: I51
    file: src/dem/scene/scene_reader.cpp
    original: '  if (!std::isfinite(v)) fail(key, yaml_value_text(n), "a finite number" + units);'
    replacement: ''
    build: [dem_unit_tests, bad_scene_tests]
    ctest: 'Table/BadScenes\.'
    why: 'the finiteness check dropped: .nan is told "expected a number > 0", not that it must be finite (killed by the nan case; .inf passes the reader, inf > 0, and the infinity case still passes: the derived scales'' check refuses it naming the key and "finite")'
  - id: I52
    file: src/dem/scene/scene_reader.cpp
    original: '    if (kv.second.IsNull() && asked_.count(key)) continue;'
    replacement: '    if (kv.second.IsNull()) continue;'
    build: [dem_unit_tests, bad_scene_tests, dem_program_tests]
    ctest: 'Scene\.NullCountsAsAbsentOnlyForKnownKeys|Table/BadScenes\.|DemCheck\.BadScenesGetExitCodeOneAndNameTheKey'
    why: 'a typo with a null value (`duraton:`) taken for an absent key and passed without a word'
  - id: I53
    file: src/dem/scene/scene_reader.cpp
    original: "      if (!seen.insert(key).second) throw SceneError(file + \": scene key '\""
    replacement: "      if (!seen.insert(key).second && false) throw SceneError(file + \": scene key '\""
    build: [bad_scene_tests, dem_program_tests]
    ctest: 'Table/BadScenes\.|DemCheck\.BadScenesGetExitCodeOneAndNameTheKey'
    why: 'duplicate keys accepted (yaml-cpp keeps the last one silently)'
  - id: I54
    file: src/dem/scene/scene_reader.cpp
    original: '  if (!n.IsScalar() || is_string_scalar(n)) return false;  // "1e-5" is a string (docs/scene.md)'
    replacement: '  if (!n.IsScalar()) return false;  // "1e-5" is a string (docs/scene.md)'
    build: [dem_unit_tests, bad_scene_tests, dem_program_tests]
    ctest: 'Scene\.QuotedScalarsAreStrings|Table/BadScenes\.|DemCheck\.BadScenesGetExitCodeOneAndNameTheKey'
    why: 'a quoted number ("1e-5") read as a number where docs/scene.md refuses a string'
  - id: I55
    file: src/dem/scene/scene.cpp
    original: '      fd.batches = (fd.total_particles + fd.batch_size - 1) / fd.batch_size;'
    replacement: '      fd.batches = fd.total_particles / fd.batch_size;'
    build: [dem_program_tests]
    ctest: 'DemCheck\.SaysHowMuchAFeedingSceneFeeds'
    why: 'the batch count of feeding.batch_size rounded down: the remainder batch never fed (3000 in batches of 700 fed as 4 batches, 2800 particles)'
  - id: I56
    file: src/dem/scene/scene.cpp
    original: "  root[\"seed\"] = s.seed;\n  root[\"time\"][\"step\"] = s.system.dt_s;"
    replacement: "  root[\"time\"][\"step\"] = s.system.dt_s;"
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeWithAnotherSceneIsRefusedAndNamesTheKey'
    why: 'the seed left out of the resolved scene: a checkpoint or finished run of another seed resumed as this run'
  - id: I57
    file: src/dem/scene/scene.cpp
    original: '  static const std::vector<std::string> kNot = {"time.duration", "time.allow_unstable", "check.impact_speed",'
    replacement: '  static const std::vector<std::string> kNot = {"seed", "time.duration", "time.allow_unstable", "check.impact_speed",'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ResumeWithAnotherSceneIsRefusedAndNamesTheKey'
    why: 'the seed among the keys no batch depends on: a checkpoint continued under another seed (its later batches drawn from another stream)'
  - id: I58
    file: src/dem/io/checkpoint.cpp
    original: '  const std::string tmp = final_path + ".tmp";'
    replacement: '  const std::string tmp = final_path;'
    build: [dem]
    ctest: '^program_durable_outputs$'
    why: 'the checkpoint written in place under its final name (renamed onto itself), where a kill leaves it half written and the previous one gone'
  - id: I59
    file: src/dem/io/checkpoint.cpp
    original: "  if (v.size() != per_particle * n)\n    throw SimulationError(\"resume: checkpoint dataset '\""
    replacement: "  if (false)\n    throw SimulationError(\"resume: checkpoint dataset '\""
    build: [dem_physics_tests]
    ctest: 'Checkpoint\.ADatasetThatDoesNotFitTheParticlesIsRefusedNamingIt'
    why: 'a checkpoint dataset''s length unchecked: a dataset of other particles read past its end'
  - id: I60
    file: src/dem/protocol/feeding.cpp
    original: '    (void)h5::File(out_path, h5::Mode::Read).verify_datasets();'
    replacement: '    (void)out_path;'
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.ADamagedFinishedRunIsRefusedOrWithRestartRerunSaying'
    why: 'a finished run''s dataset checksums unread at a resume: a run with a flipped byte in /profile taken as done'
  - id: I61
    file: src/dem/protocol/feeding.cpp
    original: "    if (!RunFile::is_finished(out_path))\n      return not_this_result("
    replacement: "    if (false)\n      return not_this_result("
    build: [protocol_program_tests]
    ctest: 'KillAndResume\.AFileThatIsNotAFinishedRunIsRefusedOrWithRestartRerunSaying'
    why: 'a file at --out that is not a finished run (its status running or failed) taken for one: "nothing to resume", exit 0'
  - id: I62
    file: src/app/dem_main.cpp
    original: '    const auto s = static_cast<std::uint64_t>(std::llround(t / dt));'
    replacement: '    const auto s = static_cast<std::uint64_t>(t / dt);'
    build: [dem_program_tests]
    ctest: 'DemRun\.SampleTimesAreTakenAtTheNearestStep'
    why: 'a sample time truncated to the step before it, not taken at the nearest (2.1e-5 / 3e-6 is 6.999999999999999)'
