// Program tests of the feeding protocol (label program), on the built `dem`:
//   * a feeding run killed with SIGKILL after its first checkpoint and resumed with --resume writes the same
//     run file, bit for bit, as an uninterrupted run (/batches, /profile, /particles, /contacts)
//   * --resume refuses a checkpoint written by another version of dem (or one without the record), naming both
//   * --resume refuses a checkpoint made under another force-sweep block size (DEM_SWEEP_BLOCK_PARTICLES)
//   * --resume refuses a checkpoint made with another scene (or one without the record of its scene), naming the
//     first changed key with its old and new values, and leaves the checkpoint as it was; a change only in
//     keys no batch depends on resumes bitwise; --restart-if-changed starts such a run afresh
//   * --resume refuses a checkpoint whose body cannot be read (a dataset gone or of the wrong length), naming
//     it; --restart-if-changed removes it and starts afresh, bitwise the uninterrupted run
//   * on a periodic scene: SIGINT, then SIGKILL of the resume, and a second resume is bitwise the uninterrupted run
//   * the same seed gives the same numbers, another seed another packing
//   * fill-height mode feeds whole batches until the free surface reaches the height, at most max_batches
//   * the two base scenes of the study (scaled down) run through `dem run` and `dem profile`; the profile file
//     has the documented datasets and kind "profile" (the run kind "run"); `dem profile` on an unfinished or a
//     missing file exits 1 with a message
//   * dem run warns before a fill height the batches cannot reach and after a slab taller than the packing, and its
//     last line counts the batches that settled
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include "../h5_damage.hpp"
#include "protocol_support.hpp"

namespace {

using namespace protocol_test;

// A small feeding scene with several batches: the paper's cylinder at D = 6 d, 240 spheres in 4 batches,
// each batch given 0.12 s to settle (so the run is a few seconds; whether the batches meet the criterion
// does not matter for determinism).
std::vector<std::string> small_feeding(const std::vector<std::string>& extra = {}) {
  return sets(concat({"container.diameter=0.012", "feeding.particles=240", "feeding.batches=4",
                      "feeding.settle.min_time=0.02", "feeding.settle.max_time=0.12"},
                     extra));
}

const std::vector<std::string> kCompared = {"/batches", "/profile", "/particles", "/contacts", "/statistics"};

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::current_path() / "protocol_tmp";
  fs::create_directories(dir);
  const std::string p = (dir / (name + "-" + std::to_string(::getpid()) + ".h5")).string();
  fs::remove(p);
  fs::remove(p + ".ckpt");
  return p;
}

void expect_identical(const std::string& a, const std::string& b) {
  for (const std::string& group : kCompared) {
    const auto da = datasets(a, group);
    EXPECT_FALSE(da.empty()) << group << " missing in " << a;
    const auto diff = differing_datasets(a, b, group);
    EXPECT_TRUE(diff.empty()) << group << ": " << diff.size() << " datasets differ, first " << (diff.empty() ? "" : diff[0]);
  }
}

TEST(KillAndResume, ResumedRunIsBitwiseTheUninterruptedRun) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string killed = temp_path("killed");
  std::vector<std::string> args = {"run", kCylinderScene, "--out", killed, "--threads", "1", "--quiet"};
  const auto overrides = small_feeding();
  args.insert(args.end(), overrides.begin(), overrides.end());
  const fs::path out = killed + ".stdout", err = killed + ".stderr";
  const pid_t pid = spawn_dem(args, out, err);
  // Kill as soon as the first checkpoint is in place (it is renamed into place, so it exists whole or not at
  // all), i.e. in the middle of batch 2 of 4.
  const auto start = std::chrono::steady_clock::now();
  bool exited = false;
  while (!fs::exists(killed + ".ckpt")) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120)) << "no checkpoint appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_FALSE(exited) << "dem exited before its first checkpoint: " << read_text(err);
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_code(pid), -SIGKILL);
  ASSERT_TRUE(fs::exists(killed + ".ckpt"));
  // Killed mid-run: nothing at the run file's own path (it is renamed into place only when finished), the
  // unfinished file under its temporary name.
  EXPECT_FALSE(fs::exists(killed)) << "a killed run left a file at its final path";
  EXPECT_EQ(status_of(killed + ".part"), "running");
  {
    const h5::File ck(killed + ".ckpt", h5::Mode::Read);
    const std::int64_t done = ck.root().attribute_int("batches_done");
    EXPECT_GE(done, 1);
    EXPECT_LT(done, 4);
  }

  // An unfinished run file is refused by `dem profile` with exit 1 and a message saying why.
  const Result refused = run_dem({"profile", killed + ".part", "--quiet"});
  EXPECT_EQ(refused.code, 1);
  EXPECT_NE(refused.err.find("not finished"), std::string::npos) << refused.err;

  std::vector<std::string> resume = args;
  resume.erase(std::find(resume.begin(), resume.end(), "--quiet"));
  resume.push_back("--resume");
  const Result r = run_dem(resume);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("resuming"), std::string::npos) << r.err;
  EXPECT_EQ(status_of(killed), "finished");
  EXPECT_FALSE(fs::exists(killed + ".ckpt")) << "the checkpoint of a finished run should be removed";
  EXPECT_FALSE(fs::exists(killed + ".part")) << "the temporary run file should have been renamed";
  expect_identical(reference, killed);
  // Resuming a finished run does nothing and leaves the file as it is.
  const Result again = run_dem(resume);
  EXPECT_EQ(again.code, 0) << again.err;
  expect_identical(reference, killed);
  fs::remove(killed);
  fs::remove(out);
  fs::remove(err);
}

// docs/run-file.md: a killed run leaves RUN.h5.part "readable for diagnosis", its /batches flushed after each batch
// (RunFile::write_batches). Killed 100 ms after the checkpoint holds two batches (the rows of batch 2 are written
// just after it, in well under that; each batch of this run settles for at least 0.1 s of simulated time, several
// hundred ms), the file holds at least the checkpoint's batches but its last (a kill between the checkpoint and
// the run file's rows leaves it one behind; a kill while the rows are rewritten is not what this tests).
// The mutation audit (docs/physics.md §13) found the flush untested: without it the rows stayed in HDF5's cache
// and a kill took them, and the test above, killing at the first checkpoint, needs none.
void kill_and_read_rows(int attempt) {
  const std::string run = temp_path("killed-rows");
  const fs::path out = run + ".stdout", err = run + ".stderr";
  constexpr std::int64_t kBatches = 6;
  std::vector<std::string> args = {"run", kCylinderScene, "--out", run, "--threads", "1", "--quiet"};
  const auto overrides = small_feeding({"feeding.batches=" + std::to_string(kBatches), "feeding.settle.min_time=0.1",
                                        "feeding.settle.max_time=0.2"});
  args.insert(args.end(), overrides.begin(), overrides.end());
  const pid_t pid = spawn_dem(args, out, err);
  const auto start = std::chrono::steady_clock::now();
  auto checkpointed = [&]() -> std::int64_t {
    if (!fs::exists(run + ".ckpt")) return 0;
    try {
      const h5::File ck(run + ".ckpt", h5::Mode::Read);
      return ck.root().attribute_int("batches_done");
    } catch (const h5::Error&) {
      return 0;  // renamed over while opened: read the next one
    }
  };
  while (checkpointed() < 2) {
    int status = 0;
    ASSERT_NE(::waitpid(pid, &status, WNOHANG), pid) << "dem exited before its second checkpoint: " << read_text(err);
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(240)) << "no second checkpoint appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_code(pid), -SIGKILL);
  const std::int64_t done = checkpointed();
  ASSERT_GE(done, 2);
  ASSERT_LT(done, kBatches) << "the run finished its batches before the kill";
  EXPECT_EQ(status_of(run + ".part"), "running");
  std::vector<std::int64_t> index;
  try {
    const h5::File part(run + ".part", h5::Mode::Read);
    index = part.root().open_group("batches").read_ints("index");
  } catch (const h5::Error& e) {
    // The one kill this test does not judge: one that landed while the rows were rewritten (under 1 ms of each
    // batch's several tens): run again. A group or rows that never reached the file fail below.
    if (std::string(e.what()).find("cannot read '/batches/") != std::string::npos && attempt < 3) {
      for (const std::string& f : {run + ".part", run + ".ckpt", out.string(), err.string()}) fs::remove(f);
      return kill_and_read_rows(attempt + 1);
    }
    ADD_FAILURE() << "the killed run's " << run << ".part cannot be read: " << e.what();
  }
  EXPECT_GE(static_cast<std::int64_t>(index.size()), done - 1)
      << "the killed run's /batches has " << index.size() << " rows, its checkpoint " << done << " batches";
  for (const std::string& f : {run + ".part", run + ".ckpt", out.string(), err.string()}) fs::remove(f);
}

TEST(KillAndResume, AKilledRunsPartFileHoldsItsBatchesUpToTheCheckpoint) { kill_and_read_rows(1); }

// Starts `dem ARGS` and kills it with SIGKILL as soon as its first checkpoint is in place (mid-run).
void kill_after_first_checkpoint(const std::vector<std::string>& args, const std::string& run) {
  const fs::path out = run + ".stdout", err = run + ".stderr";
  const pid_t pid = spawn_dem(args, out, err);
  const auto start = std::chrono::steady_clock::now();
  while (!fs::exists(run + ".ckpt")) {
    int status = 0;
    ASSERT_NE(::waitpid(pid, &status, WNOHANG), pid) << "dem exited before its first checkpoint: " << read_text(err);
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120)) << "no checkpoint appeared";
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ::kill(pid, SIGKILL);
  EXPECT_EQ(wait_code(pid), -SIGKILL);
  fs::remove(out);
  fs::remove(err);
}

// A checkpoint as a dem before this check wrote it: without the root attribute scene_yaml.
// Runs `args` (quiet) and kills it once its first checkpoint is in place, which must then exist.
void kill_after_first_checkpoint_of(const std::vector<std::string>& args, const std::string& run) {
  kill_after_first_checkpoint(concat(args, {"--quiet"}), run);
  ASSERT_TRUE(fs::exists(run + ".ckpt"));
}

// --restart-if-changed (the pipeline's) after a refused resume: the checkpoint is removed and the run starts
// afresh, ending as the uninterrupted run `reference`.
void expect_restarted_afresh(const std::vector<std::string>& resume, const std::string& checkpoint,
                             const std::string& reference, const std::string& run) {
  const Result restarted = run_dem(concat(resume, {"--restart-if-changed"}));
  ASSERT_EQ(restarted.code, 0) << restarted.err;
  EXPECT_NE(restarted.err.find("removed the checkpoint " + checkpoint), std::string::npos) << restarted.err;
  EXPECT_EQ(restarted.err.find("resuming"), std::string::npos) << restarted.err;
  expect_identical(reference, run);
  EXPECT_FALSE(fs::exists(checkpoint));
}

// `dem run` of the small feeding scene into `run`, on one thread.
std::vector<std::string> small_feeding_args(const std::string& run) {
  std::vector<std::string> args = {"run", kCylinderScene, "--out", run, "--threads", "1"};
  const auto overrides = small_feeding();
  args.insert(args.end(), overrides.begin(), overrides.end());
  return args;
}

void drop_scene_record(const std::string& checkpoint) {
  const hid_t f = H5Fopen(checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << checkpoint;
  EXPECT_GE(H5Adelete(f, "scene_yaml"), 0);
  H5Fclose(f);
}

TEST(KillAndResume, ResumeWithAnotherSceneIsRefusedAndNamesTheKey) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("changed");
  const std::string checkpoint = run + ".ckpt", saved = run + ".ckpt.saved";
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  fs::copy_file(checkpoint, saved, fs::copy_options::overwrite_existing);
  const std::vector<std::string> resume = concat(args, {"--resume"});

  // The reviewer's case: batch 1 ran with mu = 0.3; resuming with mu = 0.6 would mix the two.
  const Result changed = run_dem(concat(resume, sets({"particles.material.sliding_friction=0.6"})));
  EXPECT_EQ(changed.code, 1) << changed.err;
  EXPECT_NE(changed.err.find("cannot resume " + run + " from its checkpoint " + checkpoint), std::string::npos)
      << changed.err;
  EXPECT_NE(changed.err.find("scene key 'particles.material.sliding_friction' was 0.3, now 0.6"), std::string::npos)
      << changed.err;
  EXPECT_EQ(read_text(checkpoint), read_text(saved)) << "a refused resume must leave the checkpoint as it was";
  EXPECT_FALSE(fs::exists(run));
  EXPECT_EQ(status_of(run + ".part"), "running") << "a refused resume must not rewrite the unfinished run file";
  // Another seed is another scene too.
  const Result seed = run_dem(concat(resume, sets({"seed=8"})));
  EXPECT_EQ(seed.code, 1);
  EXPECT_NE(seed.err.find("scene key 'seed' was 1, now 8"), std::string::npos) << seed.err;

  // Keys no batch depends on (the stability check's switch and speed) may change: bitwise the same run. (The
  // plain run's output keys, once among them, are refused in a feeding scene at other values than their defaults.)
  const std::vector<std::string> harmless_keys = sets({"time.allow_unstable=true", "check.impact_speed=1.5"});
  const Result harmless = run_dem(concat(resume, harmless_keys));
  ASSERT_EQ(harmless.code, 0) << harmless.err;
  EXPECT_NE(harmless.err.find("only in keys no batch depends on"), std::string::npos) << harmless.err;
  EXPECT_NE(harmless.err.find("resuming"), std::string::npos) << harmless.err;
  expect_identical(reference, run);
  // A finished run of another scene is not taken for this one's result either.
  const Result finished = run_dem(concat(concat(resume, harmless_keys), sets({"feeding.settle.max_time=0.1"})));
  EXPECT_EQ(finished.code, 1) << finished.err;
  EXPECT_NE(finished.err.find(run + " is a finished run of another scene: scene key 'feeding.settle.max_time' was 0.12, now 0.1"),
            std::string::npos) << finished.err;

  // A checkpoint without the record (an older dem's) cannot be checked: refused, and kept.
  fs::remove(run);
  fs::copy_file(saved, checkpoint, fs::copy_options::overwrite_existing);
  drop_scene_record(checkpoint);
  const Result old = run_dem(resume);
  EXPECT_EQ(old.code, 1) << old.err;
  EXPECT_NE(old.err.find("no record of the scene it was made with"), std::string::npos) << old.err;
  EXPECT_TRUE(fs::exists(checkpoint));
  // --restart-if-changed (the pipeline's): the unverifiable checkpoint is removed and the run starts afresh.
  expect_restarted_afresh(resume, checkpoint, reference, run);
  fs::remove(run);
  fs::remove(saved);
}

// Flips one byte in every stored copy of `piece` (a piece of the checkpoint's scene text; HDF5 may keep a stale
// copy of an overwritten attribute) and returns how many it found.
int damage_every_copy(const std::string& path, const std::string& piece) {
  std::string bytes = read_text(path);
  int found = 0;
  for (std::size_t at = bytes.find(piece); at != std::string::npos; at = bytes.find(piece, at + 1), ++found)
    bytes[at + 1] = static_cast<char>(bytes[at + 1] ^ 0x01);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  return found;
}

// A flipped byte in the checkpoint's scene attribute: HDF5's metadata checksum (the 1.8 format's) catches it, and
// the resume must say the checkpoint is damaged. The HDF5 layer took the failed lookup for an absent attribute,
// and the refusal said "no record of the scene it was made with (written by an older dem)".
TEST(KillAndResume, DamagedCheckpointSceneIsRefusedAsDamagedNotAsOlder) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("damaged-scene");
  const std::string checkpoint = run + ".ckpt";
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  std::string scene;
  {
    const h5::File ck(checkpoint, h5::Mode::Read);
    scene = ck.root().attribute_string("scene_yaml");
  }
  const std::size_t key = scene.find("sliding_friction: ");
  ASSERT_NE(key, std::string::npos) << scene;
  ASSERT_GE(damage_every_copy(checkpoint, scene.substr(key, 24)), 1);
  const std::vector<std::string> resume = concat(args, {"--resume"});
  const Result damaged = run_dem(resume);
  EXPECT_EQ(damaged.code, 1) << damaged.err;
  EXPECT_NE(damaged.err.find("cannot resume " + run + " from its checkpoint " + checkpoint + ": it cannot be read"),
            std::string::npos) << damaged.err;
  EXPECT_NE(damaged.err.find("damaged on disk?"), std::string::npos) << damaged.err;
  EXPECT_NE(damaged.err.find("checksum"), std::string::npos) << damaged.err;
  EXPECT_EQ(damaged.err.find("older dem"), std::string::npos) << damaged.err;
  EXPECT_TRUE(fs::exists(checkpoint));
  expect_restarted_afresh(resume, checkpoint, reference, run);
  fs::remove(run);
}

// Flips one byte of the stored data of dataset `name` (its first chunk's first byte), not of the file's metadata.
void flip_first_data_byte(const std::string& path, const std::string& name) {
  const haddr_t at = test_damage::first_data_byte(path, name);
  ASSERT_NE(at, HADDR_UNDEF) << name << " in " << path;
  test_damage::flip_byte(path, at);
}

// A finished run file damaged on disk (a flipped byte in its scene attribute, caught by HDF5's metadata
// checksum) or one that is not HDF5: --resume took it for unfinished and reran it from scratch with no word, so
// the user never learnt that the result was damaged. Now --resume refuses it naming the file and HDF5's reason,
// and leaves it as it was (like a checkpoint that cannot be read); --restart-if-changed (the pipeline's) says
// why and runs it afresh, bitwise the uninterrupted run. The same for damage in a dataset's values (a small
// uncompressed one of /profile, a compressed one of /particles): reading the status and the scene checks only
// the metadata, so such a run was taken as finished ("nothing to resume") and its wrong numbers fitted.
TEST(KillAndResume, ADamagedFinishedRunIsRefusedOrWithRestartRerunSaying) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("damaged-finished");
  const std::vector<std::string> resume = concat(small_feeding_args(run), {"--resume"});
  std::string scene;
  {
    const h5::File f(reference, h5::Mode::Read);
    scene = f.root().attribute_string("scene_yaml");
  }
  const std::size_t key = scene.find("sliding_friction: ");
  ASSERT_NE(key, std::string::npos) << scene;
  struct Damage {
    std::string what, named;
    std::function<void()> apply;
  };
  const std::vector<Damage> damages = {
      {"a flipped byte in the scene attribute", "checksum",
       [&] {
         fs::copy_file(reference, run, fs::copy_options::overwrite_existing);
         ASSERT_GE(damage_every_copy(run, scene.substr(key, 24)), 1);
       }},
      {"a file that is not HDF5", "cannot be read (", [&] { std::ofstream(run, std::ios::binary) << "notes\n"; }},
      {"a flipped byte in /profile data", "dataset '/profile/branch/sigma_zz_Pa' in " + run + ": ",
       [&] {
         fs::copy_file(reference, run, fs::copy_options::overwrite_existing);
         flip_first_data_byte(run, "/profile/branch/sigma_zz_Pa");
       }},
      {"a flipped byte in /particles data", "dataset '/particles/position_m' in " + run + ": ",
       [&] {
         fs::copy_file(reference, run, fs::copy_options::overwrite_existing);
         flip_first_data_byte(run, "/particles/position_m");
       }},
  };
  for (const Damage& damage : damages) {
    SCOPED_TRACE(damage.what);
    damage.apply();
    const std::string damaged = read_text(run);
    const Result refused = run_dem(resume);
    EXPECT_EQ(refused.code, 1) << refused.err;
    EXPECT_NE(refused.err.find("cannot resume " + run + ": the file there is not this run's result: it cannot be read ("),
              std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find(damage.named), std::string::npos) << refused.err;
    EXPECT_EQ(read_text(run), damaged) << "a refused resume must leave the file as it was";
    const Result restarted = run_dem(concat(resume, {"--restart-if-changed"}));
    ASSERT_EQ(restarted.code, 0) << restarted.err;
    EXPECT_NE(restarted.err.find(run + " cannot be read ("), std::string::npos) << restarted.err;
    EXPECT_NE(restarted.err.find("running it afresh"), std::string::npos) << restarted.err;
    expect_identical(reference, run);
  }
  fs::remove(run);
}

// A file at --out whose status is not "finished" (RunFile renames only finished runs there, so another program
// or an edit put it there) is no result: a resume refuses it, naming why, and leaves it as it was; with
// --restart-if-changed it is run afresh. The mutation audit (docs/physics.md §13) found this untested: a status
// check that took every readable file of this scene for finished let the resume say "nothing to resume", exit 0.
TEST(KillAndResume, AFileThatIsNotAFinishedRunIsRefusedOrWithRestartRerunSaying) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("not-finished");
  const std::vector<std::string> resume = concat(small_feeding_args(run), {"--resume"});
  fs::copy_file(reference, run, fs::copy_options::overwrite_existing);
  {
    h5::File f(run, h5::Mode::ReadWrite);
    f.root().set_attribute("status", "interrupted");
  }
  const std::string edited = read_text(run);
  const Result refused = run_dem(resume);
  EXPECT_EQ(refused.code, 1) << refused.err;
  EXPECT_NE(refused.err.find("cannot resume " + run + ": the file there is not this run's result: it is not a "
                             "finished run (its status is not 'finished')"),
            std::string::npos)
      << refused.err;
  EXPECT_EQ(read_text(run), edited) << "a refused resume must leave the file as it was";
  const Result restarted = run_dem(concat(resume, {"--restart-if-changed"}));
  ASSERT_EQ(restarted.code, 0) << restarted.err;
  EXPECT_NE(restarted.err.find(run + " is not a finished run (its status is not 'finished'); running it afresh"),
            std::string::npos)
      << restarted.err;
  expect_identical(reference, run);
  fs::remove(run);
}

// A checkpoint as another dem wrote it: its program_version replaced by `version`, or removed (empty: a dem
// before checkpoints recorded it).
void set_checkpoint_version(const std::string& checkpoint, const std::string& version) {
  const hid_t f = H5Fopen(checkpoint.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << checkpoint;
  ASSERT_GE(H5Adelete(f, "program_version"), 0) << "the checkpoint has no program_version";
  H5Fclose(f);
  if (!version.empty()) {
    h5::File ck(checkpoint, h5::Mode::ReadWrite);
    ck.root().set_attribute("program_version", version);
    ck.close();
  }
}

// A run killed under one engine and resumed under another would be neither engine's run (the batches before the
// checkpoint from one, those after from the other) and its file would name only the second: --resume refuses a
// checkpoint of another dem version, or of an unknown one, naming both versions and keeping the checkpoint;
// --restart-if-changed (the pipeline's, after a commit that changed the engine) starts afresh.
TEST(KillAndResume, ResumeOfAnotherEnginesCheckpointIsRefused) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("other-engine");
  const std::string checkpoint = run + ".ckpt", saved = run + ".ckpt.saved";
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  const std::vector<std::string> resume = concat(args, {"--resume"});
  const Result version = run_dem({"--version"});
  ASSERT_EQ(version.code, 0);
  const std::string ours = version.out.substr(0, version.out.find_last_not_of("\n") + 1);
  {
    const h5::File ck(checkpoint, h5::Mode::Read);
    EXPECT_EQ(ck.root().attribute_string("program_version"), ours);
  }
  set_checkpoint_version(checkpoint, "0.0.1+000000000000");
  fs::copy_file(checkpoint, saved, fs::copy_options::overwrite_existing);
  const Result other = run_dem(resume);
  EXPECT_EQ(other.code, 1) << other.err;
  EXPECT_NE(other.err.find("cannot resume " + run + " from its checkpoint " + checkpoint +
                           ": it was made by another version of dem: 0.0.1+000000000000, this is " + ours),
            std::string::npos) << other.err;
  EXPECT_EQ(read_text(checkpoint), read_text(saved)) << "a refused resume must leave the checkpoint as it was";
  EXPECT_FALSE(fs::exists(run));
  set_checkpoint_version(checkpoint, "");
  const Result unknown = run_dem(resume);
  EXPECT_EQ(unknown.code, 1) << unknown.err;
  EXPECT_NE(unknown.err.find("no record of the dem that wrote it"), std::string::npos) << unknown.err;
  fs::copy_file(saved, checkpoint, fs::copy_options::overwrite_existing);
  expect_restarted_afresh(resume, checkpoint, reference, run);
  fs::remove(run);
  fs::remove(saved);
}

// The force sweep's largest block (DEM_SWEEP_BLOCK_PARTICLES, step/parallel.hpp) is part of the summation order:
// a run killed under one block size and resumed under another would be neither size's run, bitwise. The run file
// and the checkpoint record it; --resume under another refuses the checkpoint, naming both sizes and keeping it,
// and under the recorded one gives the uninterrupted run bit for bit.
TEST(KillAndResume, ResumeUnderAnotherSweepBlockIsRefused) {
  ASSERT_EQ(std::getenv("DEM_SWEEP_BLOCK_PARTICLES"), nullptr) << "the test sets the variable itself";
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  {
    const h5::File f(reference, h5::Mode::Read);
    EXPECT_EQ(f.root().attribute_int("sweep_block_particles"), 8192) << "the documented default";
  }
  const std::string run = temp_path("other-block");
  const std::string checkpoint = run + ".ckpt", saved = run + ".ckpt.saved";
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  {
    const h5::File ck(checkpoint, h5::Mode::Read);
    EXPECT_EQ(ck.root().attribute_int("sweep_block_particles"), 8192);
  }
  fs::copy_file(checkpoint, saved, fs::copy_options::overwrite_existing);
  const std::vector<std::string> resume = concat(args, {"--resume"});
  ASSERT_EQ(::setenv("DEM_SWEEP_BLOCK_PARTICLES", "64", 1), 0);
  const Result other = run_dem(resume);
  ::unsetenv("DEM_SWEEP_BLOCK_PARTICLES");
  EXPECT_EQ(other.code, 1) << other.err;
  EXPECT_NE(other.err.find("cannot resume " + run + " from its checkpoint " + checkpoint +
                           ": it was made with the force sweep's largest block of 8192 particles "
                           "(DEM_SWEEP_BLOCK_PARTICLES), this run has 64"),
            std::string::npos) << other.err;
  EXPECT_EQ(read_text(checkpoint), read_text(saved)) << "a refused resume must leave the checkpoint as it was";
  EXPECT_FALSE(fs::exists(run));
  const Result same = run_dem(resume);
  ASSERT_EQ(same.code, 0) << same.err;
  expect_identical(reference, run);
  fs::remove(run);
  fs::remove(saved);
}

// A checkpoint that cannot be read (a kill never leaves one, it is renamed into place whole; a machine that
// crashed before the data reached the disk can): --resume refuses it, saying so, and keeps it;
// --restart-if-changed (the pipeline's) removes it and starts afresh, instead of failing on it at every attempt.
TEST(KillAndResume, AnUnreadableCheckpointIsRefusedOrWithRestartRemoved) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("unreadable");
  const std::string checkpoint = run + ".ckpt";
  const std::vector<std::string> args = concat(small_feeding_args(run), {"--resume"});
  for (const std::string& content : {std::string(), std::string("\x89HDF\r\n\x1a\ngarbage")}) {
    SCOPED_TRACE(content.empty() ? "an empty checkpoint" : "a checkpoint that is not HDF5");
    {
      std::ofstream(checkpoint, std::ios::binary) << content;
    }
    const Result refused = run_dem(args);
    EXPECT_EQ(refused.code, 1) << refused.err;
    EXPECT_NE(refused.err.find("cannot resume " + run + " from its checkpoint " + checkpoint + ": it cannot be read"),
              std::string::npos) << refused.err;
    EXPECT_EQ(read_text(checkpoint), content) << "a refused resume must leave the checkpoint as it was";
    EXPECT_FALSE(fs::exists(run));
    const Result restarted = run_dem(concat(args, {"--restart-if-changed"}));
    ASSERT_EQ(restarted.code, 0) << restarted.err;
    EXPECT_NE(restarted.err.find("removed the checkpoint " + checkpoint), std::string::npos) << restarted.err;
    expect_identical(reference, run);
    EXPECT_FALSE(fs::exists(checkpoint));
    fs::remove(run);
  }
}

// A checkpoint whose root attributes (scene, version) can be read but whose body cannot: a dataset gone (a
// damaged block of the file) or of another length than the particles'. --resume refuses it naming the
// dataset, and keeps it; --restart-if-changed removes it and starts afresh, from the state a run from the
// beginning starts from. The damage is to /batches (read last, after the particles and the random
// generator's state have been restored) or to /particles/velocity (read after the positions): a restart that
// kept what the failed read had filled in would not be the uninterrupted run. (Before: only the root
// attributes were read inside the check; these errors came from the read after it, exit 1 with
// --restart-if-changed too, the checkpoint kept: the pipeline failed on it at every attempt.)
void delete_dataset(const std::string& file, const std::string& path) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0) << file;
  EXPECT_GE(H5Ldelete(f, path.c_str(), H5P_DEFAULT), 0) << path;
  H5Fclose(f);
}

TEST(KillAndResume, ACheckpointWithADamagedDatasetIsRefusedOrWithRestartRemoved) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string run = temp_path("damaged");
  const std::string checkpoint = run + ".ckpt", saved = run + ".ckpt.saved";
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  fs::copy_file(checkpoint, saved, fs::copy_options::overwrite_existing);
  const std::vector<std::string> resume = concat(args, {"--resume"});
  struct Damage {
    std::string what, named;
    std::function<void()> apply;
  };
  const std::vector<Damage> damages = {
      {"/batches/time_s removed", "time_s", [&] { delete_dataset(checkpoint, "/batches/time_s"); }},
      {"/particles/velocity of one particle", "/particles/velocity", [&] {
         delete_dataset(checkpoint, "/particles/velocity");
         h5::File ck(checkpoint, h5::Mode::ReadWrite);
         h5::Group pg = ck.root().open_group("particles");
         pg.write("velocity", std::vector<double>{0, 0, 0}, 1, 3);
         ck.close();
       }}};
  for (const Damage& damage : damages) {
    SCOPED_TRACE(damage.what);
    fs::remove(run);
    fs::copy_file(saved, checkpoint, fs::copy_options::overwrite_existing);
    damage.apply();
    const std::string damaged = read_text(checkpoint);
    const Result refused = run_dem(resume);
    EXPECT_EQ(refused.code, 1) << refused.err;
    EXPECT_NE(refused.err.find("cannot resume " + run + " from its checkpoint " + checkpoint + ": it cannot be read ("),
              std::string::npos) << refused.err;
    EXPECT_NE(refused.err.find(damage.named), std::string::npos) << refused.err;
    EXPECT_EQ(read_text(checkpoint), damaged) << "a refused resume must leave the checkpoint as it was";
    EXPECT_FALSE(fs::exists(run));
    expect_restarted_afresh(resume, checkpoint, reference, run);
  }
  fs::remove(run);
  fs::remove(saved);
}

// The end-to-end resume on a periodic scene (the other test resumes the cylinder): the paper's periodic box
// at 8 d x 8 d, 600 spheres in 4 batches. SIGINT after the first checkpoint stops the run at its next
// settling check (exit 130, the unfinished file marked "interrupted", the checkpoint kept); the resume is
// killed with SIGKILL after its own first checkpoint (the next batch's); the second resume ends bitwise as
// the uninterrupted run, with the same step count.
std::vector<std::string> periodic_feeding() {
  return sets({"container.box=[0.016,0.016]", "feeding.particles=600", "feeding.batches=4",
               "feeding.settle.min_time=0.02", "feeding.settle.max_time=0.12"});
}

// Starts `args` and sends `signal` once a checkpoint of `run` other than the one in place at the start (its
// inode: each is a new file renamed into place) is there; returns the exit code (-signal when killed).
int signal_after_next_checkpoint(const std::vector<std::string>& args, const std::string& run, int signal) {
  auto inode = [&]() -> ino_t {
    struct stat st {};
    return ::stat((run + ".ckpt").c_str(), &st) == 0 ? st.st_ino : 0;
  };
  const ino_t before = inode();
  const fs::path out = run + ".stdout", err = run + ".stderr";
  const pid_t pid = spawn_dem(args, out, err);
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const ino_t now = inode();
    if (now != 0 && now != before) break;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      ADD_FAILURE() << "dem exited before a new checkpoint appeared: " << read_text(err);
      return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    }
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(120)) {
      ::kill(pid, SIGKILL);
      wait_code(pid);
      ADD_FAILURE() << "no new checkpoint appeared";
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ::kill(pid, signal);
  const int code = wait_code(pid);
  fs::remove(out);
  fs::remove(err);
  return code;
}

TEST(KillAndResume, PeriodicSceneInterruptedAndKilledResumesBitwise) {
  const std::string reference = cached_run("periodic-feeding", kPeriodicScene, periodic_feeding());
  const std::string run = temp_path("periodic");
  const std::vector<std::string> args = concat({"run", kPeriodicScene, "--out", run, "--threads", "1", "--quiet"},
                                               periodic_feeding());
  const std::vector<std::string> resume = concat(args, {"--resume"});
  EXPECT_EQ(signal_after_next_checkpoint(args, run, SIGINT), 128 + SIGINT);
  EXPECT_FALSE(fs::exists(run)) << "an interrupted run left a file at its final path";
  EXPECT_EQ(status_of(run + ".part"), "interrupted");
  ASSERT_TRUE(fs::exists(run + ".ckpt"));
  std::int64_t interrupted_after = 0;
  {
    const h5::File ck(run + ".ckpt", h5::Mode::Read);
    interrupted_after = ck.root().attribute_int("batches_done");
  }
  EXPECT_GE(interrupted_after, 1);
  ASSERT_LT(interrupted_after, 3) << "the run must be stopped early enough for its resume to be killed mid-run";
  EXPECT_EQ(signal_after_next_checkpoint(resume, run, SIGKILL), -SIGKILL);
  EXPECT_FALSE(fs::exists(run)) << "a killed resume left a file at its final path";
  {
    const h5::File ck(run + ".ckpt", h5::Mode::Read);
    EXPECT_GT(ck.root().attribute_int("batches_done"), interrupted_after) << "the resume made no progress";
  }
  const Result r = run_dem(resume);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(status_of(run), "finished");
  EXPECT_FALSE(fs::exists(run + ".ckpt"));
  EXPECT_FALSE(fs::exists(run + ".part"));
  expect_identical(reference, run);
  {
    const h5::File a(reference, h5::Mode::Read), b(run, h5::Mode::Read);
    EXPECT_EQ(a.root().attribute_int("steps"), b.root().attribute_int("steps"));
    EXPECT_EQ(a.root().open_group("container").attribute_string("side"), "periodic");
  }
  fs::remove(run);
}

TEST(Seeds, SameSeedSameNumbersOtherSeedOtherPacking) {
  const std::string reference = cached_run("small-feeding", kCylinderScene, small_feeding());
  const std::string same = temp_path("same-seed");
  const std::string other = temp_path("other-seed");
  for (const auto& [path, extra] : {std::pair{same, std::vector<std::string>{}},
                                    std::pair{other, std::vector<std::string>{"seed=2"}}}) {
    std::vector<std::string> args = {"run", kCylinderScene, "--out", path, "--threads", "1", "--quiet"};
    const auto o = small_feeding(extra);
    args.insert(args.end(), o.begin(), o.end());
    const Result r = run_dem(args);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  expect_identical(reference, same);
  // Another seed: the same number of spheres, but placed elsewhere, so another packing and other forces.
  {
    const h5::File f(other, h5::Mode::Read);
    EXPECT_EQ(f.root().attribute_int("seed"), 2);
  }
  const auto x1 = read_doubles(reference, "particles", "position_m");
  const auto x2 = read_doubles(other, "particles", "position_m");
  ASSERT_EQ(x1.size(), x2.size());
  std::size_t moved = 0;
  for (std::size_t k = 0; k < x1.size(); ++k) moved += std::abs(x1[k] - x2[k]) > 1e-4 ? 1 : 0;
  EXPECT_GT(moved, x1.size() / 2) << "most coordinates should differ by more than 0.05 d";
  const auto b1 = read_doubles(reference, "batches", "bottom_force_z_N");
  const auto b2 = read_doubles(other, "batches", "bottom_force_z_N");
  ASSERT_EQ(b1.size(), b2.size());
  EXPECT_NE(b1.back(), b2.back());
  EXPECT_FALSE(differing_datasets(reference, other, "/contacts").empty());
  fs::remove(same);
  fs::remove(other);
}

// Fill-height mode (docs/scene.md, feeding): whole batches of feeding.batch_size until the free surface
// (/batches/fill_height_m) reaches feeding.fill_height. In the D = 8 d silo a batch of 100 spheres adds about
// 1.9 d = 3.7 mm (100 v / (A phi) at phi ~ 0.6), so a target of 10 mm is crossed in the middle of the third
// batch: that batch is fed whole, the run stops after it, and the free surface ends above the target. With
// feeding.max_batches = 2 the target is not reached: the run finishes after two batches with a warning
// naming the height.
TEST(FillHeight, TheBatchThatReachesTheHeightIsFedWholeAndTheRunStops) {
  const std::vector<std::string> mode = sets({"container.diameter=0.016", "feeding.particles=null",
                                              "feeding.batches=null", "feeding.batch_size=100",
                                              "feeding.fill_height=0.01"});
  const std::string path = temp_path("fill-height");
  std::vector<std::string> args = concat({"run", kCylinderScene, "--out", path, "--threads", "1", "--quiet"}, mode);
  Result r = run_dem(args);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto fill = read_doubles(path, "batches", "fill_height_m");
  const auto n = read_ints(path, "batches", "n_particles");
  ASSERT_GE(fill.size(), 2u);
  for (std::size_t b = 0; b < n.size(); ++b) EXPECT_EQ(n[b], 100 * static_cast<std::int64_t>(b + 1)) << "batch " << b;
  for (std::size_t b = 0; b + 1 < fill.size(); ++b) EXPECT_LT(fill[b], 0.01) << "batch " << b;
  EXPECT_GT(fill.back(), 0.01);  // crossed inside the last batch, which was still fed whole
  EXPECT_EQ(r.err.find("was not reached"), std::string::npos) << r.err;
  fs::remove(path);

  r = run_dem(concat(args, sets({"feeding.max_batches=2"})));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(read_ints(path, "batches", "n_particles"), (std::vector<std::int64_t>{100, 200}));
  EXPECT_NE(r.err.find("the fill height 0.01 m was not reached in feeding.max_batches = 2 batches (the packing reached "),
            std::string::npos) << r.err;
  {  // the height it names is the last batch's, as the run file records it
    const auto reached = read_doubles(path, "batches", "fill_height_m");
    ASSERT_FALSE(reached.empty());
    std::ostringstream text;
    text << "(the packing reached " << reached.back() << " m)";
    EXPECT_LT(reached.back(), 0.01);
    EXPECT_NE(r.err.find(text.str()), std::string::npos) << r.err;
  }
  fs::remove(path);
  fs::remove(fs::path(path).replace_extension(".xdmf"));  // dem run's ParaView description beside the run file
}

// A fill height that max_batches batches of batch_size cannot reach is warned about before the run (dem check and
// dem run, exit 0): 2 batches of 100 spheres in D = 8 d fill at most 13.9 mm at a packing fraction of 0.35 (plus one
// diameter), so 0.05 m is warned and the test's 0.01 m (reached in the third batch above) is not. Before, the run fed
// every batch and warned only at its end.
TEST(FillHeight, AHeightTheBatchesCannotReachIsWarnedBeforeTheRun) {
  const std::vector<std::string> mode = sets({"container.diameter=0.016", "feeding.particles=null",
                                              "feeding.batches=null", "feeding.batch_size=100",
                                              "feeding.max_batches=2"});
  Result r = run_dem(concat({"check", kCylinderScene, "--quiet"}, concat(mode, sets({"feeding.fill_height=0.05"}))));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("feeding.fill_height = 0.05 m cannot be reached: feeding.max_batches = 2 batches of "
                       "feeding.batch_size = 100 spheres fill at most about 0.0139"),
            std::string::npos)
      << r.err;
  r = run_dem(concat({"check", kCylinderScene, "--quiet"}, concat(mode, sets({"feeding.fill_height=0.01"}))));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("cannot be reached"), std::string::npos) << r.err;
  // A cylinder narrower than 3 largest diameters takes one diameter per sphere: 200 spheres reach at most 0.4 m.
  r = run_dem(concat({"check", kCylinderScene, "--quiet"},
                     concat(mode, sets({"container.diameter=0.005", "feeding.fill_height=0.41"}))));
  EXPECT_NE(r.err.find("fill at most about 0.4 m of this container (one largest diameter per sphere)"), std::string::npos)
      << r.err;
  r = run_dem(concat({"check", kCylinderScene, "--quiet"},
                     concat(mode, sets({"container.diameter=0.005", "feeding.fill_height=0.39"}))));
  EXPECT_EQ(r.err.find("cannot be reached"), std::string::npos) << r.err;
}

// dem run writes the slab profile of the final packing, and warns, as dem profile does, of a measure.slab_height
// taller than the packing (no slab wholly below the free surface): the run of 240 spheres in D = 6 d (about 2 cm
// tall) with slabs of 0.1 m gave one slab averaged over empty space with no word. The scene's 6 mm is not warned;
// that run's last line says how many of its batches settled.
TEST(BaseScenes, RunWarnsOfASlabTallerThanThePacking) {
  const std::string path = temp_path("tall-slab");
  Result r = run_dem(concat({"run", kCylinderScene, "--out", path, "--threads", "1", "--quiet", "--no-xdmf"},
                            small_feeding({"measure.slab_height=0.1"})));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("dem: warning: measure.slab_height = 0.1 m is taller than the packing (free surface at "),
            std::string::npos)
      << r.err;
  fs::remove(path);
  r = run_dem(concat({"run", kCylinderScene, "--out", path, "--threads", "1", "--no-xdmf"}, small_feeding()));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("taller than the packing"), std::string::npos) << r.err;
  // The last line counts the batches that settled (/batches/settled), the others' warnings having scrolled away.
  const auto settled = read_ints(path, "batches", "settled");
  ASSERT_EQ(settled.size(), 4u);
  const auto n = std::count(settled.begin(), settled.end(), 1);
  EXPECT_NE(r.err.find("; " + std::to_string(n) + " of 4 batches settled" +
                       (n < 4 ? " (the others ran to feeding.settle.max_time)\n" : "\n")),
            std::string::npos)
      << r.err;
  fs::remove(path);
}

// The documented datasets of a slab profile (docs/run-file.md, /profile/<assignment>).
const std::vector<std::string> kProfileDatasets = {
    "z_bottom_m", "z_top_m", "z_centre_m", "depth_m", "sigma_zz_Pa", "sigma_rr_Pa", "sigma_tt_Pa", "sigma_rz_Pa",
    "sigma_xx_Pa", "sigma_yy_Pa", "sigma_xy_Pa", "sigma_xz_Pa", "sigma_yz_Pa", "sigma_h_Pa", "antisymmetric_norm_Pa",
    "packing_fraction", "coordination", "pair_coordination", "n_particles", "wall_pressure_Pa", "wall_shear_Pa", "k_mean", "k_rr",
    "k_wall", "mobilisation", "mean_normal_force_N", "sliding_fraction", "wall_sliding_fraction"};
const std::vector<std::string> kBatchDatasets = {
    "index", "time_s", "n_particles", "mass_kg", "fill_height_m", "max_top_m", "bottom_force_z_N",
    "bottom_stress_Pa", "wall_force_z_N", "wall_force_normal_N", "kinetic_energy_J", "settled", "settle_time_s"};

void check_base_scene(const std::string& run, const std::string& side) {
  const h5::File f(run, h5::Mode::Read);
  const h5::Group root = f.root();
  EXPECT_EQ(root.attribute_int("schema_version"), 1);
  EXPECT_EQ(root.attribute_string("status"), "finished");
  EXPECT_EQ(root.open_group("container").attribute_string("side"), side);
  const h5::Group batches = root.open_group("batches");
  for (const auto& name : kBatchDatasets) EXPECT_TRUE(batches.has(name)) << "/batches/" << name;
  const std::size_t n_batches = batches.read_doubles("time_s").size();
  EXPECT_GE(n_batches, 3u);
  for (const auto& name : kBatchDatasets) EXPECT_EQ(batches.shape(name), std::vector<std::size_t>{n_batches}) << name;

  // `dem profile --out` recomputes the final packing's profile from /particles and /contacts: it has the
  // documented datasets, and it is exactly what the run measured itself.
  const std::string prof = temp_path("profile-" + side);
  const Result r = run_dem({"profile", run, "--out", prof});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("free surface at"), std::string::npos) << r.out;
  const h5::File pf(prof, h5::Mode::Read);
  const h5::Group proot = pf.root();
  EXPECT_EQ(proot.attribute_string("status"), "finished");
  EXPECT_EQ(proot.attribute_string("kind"), "profile");
  EXPECT_EQ(root.attribute_string("kind"), "run");
  for (const std::string assignment : {"centre", "branch"}) {
    ASSERT_TRUE(proot.has("profile/" + assignment)) << assignment;
    const h5::Group g = proot.open_group("profile").open_group(assignment);
    for (const std::string attr : {"slab_height_m", "surface_height_m", "bulk_packing_fraction", "assignment"})
      EXPECT_TRUE(g.has_attribute(attr)) << assignment << " @" << attr;
    EXPECT_EQ(g.attribute_string("assignment"), assignment);
    const std::size_t slabs = g.read_doubles("z_bottom_m").size();
    EXPECT_GE(slabs, 3u);
    for (const auto& name : kProfileDatasets) {
      ASSERT_TRUE(g.has(name)) << "/profile/" << assignment << "/" << name;
      EXPECT_EQ(g.read_doubles(name).size(), slabs) << name;
      EXPECT_FALSE(g.dataset_attribute_string(name, "unit").empty()) << name;
    }
    EXPECT_NEAR(g.attribute_double("slab_height_m"), 6e-3, 1e-15);  // the base scenes' 3 d
  }
  EXPECT_TRUE(proot.has("statistics"));
  EXPECT_TRUE(differing_datasets(run, prof, "/profile").empty());
  EXPECT_TRUE(differing_datasets(run, prof, "/statistics").empty());
  // Another slab height gives another slab count (ceil(top / h) slabs of h = d).
  const std::string thin_prof = temp_path("thin-profile-" + side);
  const Result thin = run_dem({"profile", run, "--slab-height", "0.002", "--out", thin_prof, "--quiet"});
  ASSERT_EQ(thin.code, 0) << thin.err;
  const auto top = read_doubles(run, "batches", "max_top_m").back();
  EXPECT_EQ(read_doubles(thin_prof, "profile/branch", "z_bottom_m").size(),
            static_cast<std::size_t>(std::ceil(top / 0.002)));
  fs::remove(prof);
  fs::remove(thin_prof);
}

TEST(BaseScenes, ScaledPeriodicSceneRunsThroughRunAndProfile) { check_base_scene(periodic_run(), "periodic"); }
TEST(BaseScenes, ScaledCylinderSceneRunsThroughRunAndProfile) { check_base_scene(cylinder_run(), "cylinder"); }

TEST(BaseScenes, ProfileOfAMissingFileExitsOne) {
  const std::string missing = (fs::current_path() / "protocol_tmp" / "no-such-run.h5").string();
  fs::remove(missing);
  const Result r = run_dem({"profile", missing});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no-such-run.h5"), std::string::npos) << r.err;
}

// A killed run's checkpoint given to dem profile was refused as "run-file schema_version -1, expected 1": it says
// now that the file is a checkpoint, after which batch, and which run to finish and give instead (the run the
// checkpoint is beside). janssen-fit, given the same checkpoint, says the same words (src/h5/run_file_kind.hpp:
// one wording for both readers; the two had each spelled it).
TEST(KillAndResume, ACheckpointGivenToProfileIsNamedAsOne) {
  const std::string run = temp_path("checkpoint-to-profile");
  const std::vector<std::string> args = small_feeding_args(run);
  ASSERT_NO_FATAL_FAILURE(kill_after_first_checkpoint_of(args, run));
  const Result r = run_dem({"profile", run + ".ckpt"});
  EXPECT_EQ(r.code, 1) << r.err;
  const std::string prefix = "dem: error: " + run + ".ckpt: is the checkpoint of an unfinished feeding run (after batch ";
  ASSERT_EQ(r.err.rfind(prefix, 0), 0u) << r.err;
  const std::size_t batch_end = r.err.find(')', prefix.size());
  ASSERT_NE(batch_end, std::string::npos) << r.err;
  const std::string batch = r.err.substr(prefix.size(), batch_end - prefix.size());
  EXPECT_GE(std::stoi(batch), 1) << r.err;
  const std::string message = run + ".ckpt: is the checkpoint of an unfinished feeding run (after batch " + batch +
                              "), not a run file: finish the run with dem run SCENE --out " + run +
                              " --resume, then give " + run;
  EXPECT_EQ(r.err, "dem: error: " + message + "\n");
#ifdef JANSSEN_FIT_EXE
  const fs::path fit_err = fs::path(run).replace_extension(".fit-stderr");
  const std::string command = std::string("'") + JANSSEN_FIT_EXE + "' case --name ckpt --out '" +
                              fs::path(run).parent_path().string() + "/ckpt-fit' '" + run + ".ckpt' 2>'" +
                              fit_err.string() + "' >/dev/null";
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << command;
  EXPECT_EQ(read_text(fit_err), "janssen-fit: error: " + message + "\n");
  fs::remove(fit_err);
#endif
  fs::remove(run + ".ckpt");
  fs::remove(run + ".part");
}

}  // namespace
