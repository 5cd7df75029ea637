// Files the project reads back are checked like decks (issue 26): a corpus of corrupted
// checkpoints, snapshots and time series, each read must fail with an io::FileError that names the
// file and the field, never return a state a run would go on with, never a bare std:: exception
// text (map::at, bad_alloc, ...). Through the command line: exit 2, never a crash or exit 0.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "io/atomic_write.hpp"
#include "io/checkpoint.hpp"
#include "io/file_check.hpp"
#include "io/snapshot.hpp"
#include "io/timeseries.hpp"
#include "support/cli.hpp"

namespace {
using namespace sheardem;
using namespace sheardem::io;
namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

class FileChecks : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sheardem_file_checks_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

// A small valid state of 6 disks in a box of 10, with 3 springs.
Checkpoint valid_checkpoint() {
  Checkpoint c;
  c.step = 100;
  c.time = 0.4;
  c.strain = 1e-3;
  c.le_offset = 0.01;
  c.box_length = 10;
  for (std::size_t i = 0; i < 6; ++i) {
    c.id.push_back((i + 2) % 6);
    c.species.push_back(std::int32_t(i % 2));
    c.diameter.push_back(i % 2 ? 1.1666 : 0.8333);
    c.x.push_back(1.0 + 1.5 * double(i));
    c.y.push_back(2.0 + 0.5 * double(i));
    for (auto* v : {&c.vx, &c.vy, &c.omega, &c.fx, &c.fy, &c.torque}) v->push_back(1e-3 * double(i));
  }
  c.particle_accumulators["dissipation"] = std::vector<double>(6, 0.5);
  c.contact_i = {0, 1, 2};
  c.contact_j = {1, 2, 3};
  c.spring_x = {1e-3, -2e-3, 0};
  c.spring_y = {0, 1e-3, 5e-4};
  for (const char* name : kCheckpointScalars) c.scalars[name] = 1.0;
  c.rng_state = {1, 2, 3, 4};
  c.deck = "[run]\ndt = 0.004\n";
  c.spectrum["blocks"] = {1.0, 2.0};
  return c;
}

Snapshot valid_snapshot() {
  const Checkpoint c = valid_checkpoint();
  Snapshot s;
  s.step = c.step;
  s.time = c.time;
  s.strain = c.strain;
  s.le_offset = c.le_offset;
  s.box_length = c.box_length;
  s.id = c.id;
  s.species = c.species;
  s.diameter = c.diameter;
  s.x = c.x;
  s.y = c.y;
  s.vx = c.vx;
  s.vy = c.vy;
  s.omega = c.omega;
  s.deck = c.deck;
  return s;
}

struct Corruption {
  const char* name;
  const char* field;  // what the message must name
  std::function<void(Checkpoint&)> apply;
};

// The cases of issue 26 (cause 1 and 4) and their neighbours.
std::vector<Corruption> checkpoint_corruptions() {
  return {
      {"nan_x", "/particles/x[3]", [](Checkpoint& c) { c.x[3] = kNaN; }},
      {"inf_y", "/particles/y[1]", [](Checkpoint& c) { c.y[1] = kInf; }},
      {"x_outside", "/particles/x[0]", [](Checkpoint& c) { c.x[0] = 10.5; }},
      {"negative_y", "/particles/y[2]", [](Checkpoint& c) { c.y[2] = -1e-9; }},
      {"nan_vx", "/particles/vx[4]", [](Checkpoint& c) { c.vx[4] = kNaN; }},
      {"inf_omega", "/particles/omega[0]", [](Checkpoint& c) { c.omega[0] = -kInf; }},
      {"nan_force", "/particles/fy[5]", [](Checkpoint& c) { c.fy[5] = kNaN; }},
      {"nan_torque", "/particles/torque[2]", [](Checkpoint& c) { c.torque[2] = kNaN; }},
      {"nan_diameter", "/particles/diameter[2]", [](Checkpoint& c) { c.diameter[2] = kNaN; }},
      {"negative_diameter", "/particles/diameter[1]", [](Checkpoint& c) { c.diameter[1] = -0.5; }},
      {"zero_diameter", "/particles/diameter[0]", [](Checkpoint& c) { c.diameter[0] = 0; }},
      {"species_5", "/particles/species[3]", [](Checkpoint& c) { c.species[3] = 5; }},
      {"duplicate_id", "/particles/id[1]", [](Checkpoint& c) { c.id[1] = c.id[0]; }},
      {"id_past_n", "/particles/id[4]", [](Checkpoint& c) { c.id[4] = 99; }},
      {"nan_accumulator", "/accumulators/dissipation[2]", [](Checkpoint& c) { c.particle_accumulators["dissipation"][2] = kNaN; }},
      {"contact_missing_id", "/contacts/j[1]", [](Checkpoint& c) { c.contact_j[1] = 1000; }},
      {"contact_self", "/contacts/i[2]", [](Checkpoint& c) { c.contact_j[2] = c.contact_i[2]; }},
      {"contact_twice", "/contacts", [](Checkpoint& c) { c.contact_i[2] = 0; c.contact_j[2] = 1; }},
      {"nan_spring", "/contacts/spring_x[0]", [](Checkpoint& c) { c.spring_x[0] = kNaN; }},
      {"too_many_springs", "/contacts/i", [](Checkpoint& c) {
         c.contact_i.assign(kMaxSpringsPerParticle + 1, 0);
         c.contact_j.clear();
         for (std::size_t k = 0; k <= kMaxSpringsPerParticle; ++k) c.contact_j.push_back(1 + k % 5);
         c.spring_x.assign(c.contact_i.size(), 0.0);
         c.spring_y.assign(c.contact_i.size(), 0.0);
       }},
      {"missing_scalar", "/scalars@shear_work", [](Checkpoint& c) { c.scalars.erase("shear_work"); }},
      {"nan_scalar", "/scalars@elastic0", [](Checkpoint& c) { c.scalars["elastic0"] = kNaN; }},
      {"negative_rebuilds", "/scalars@rebuilds", [](Checkpoint& c) { c.scalars["rebuilds"] = -1; }},
      {"negative_step", "/@step", [](Checkpoint& c) { c.step = -5; }},
      {"nan_time", "/@time", [](Checkpoint& c) { c.time = kNaN; }},
      {"nan_strain", "/@strain", [](Checkpoint& c) { c.strain = kNaN; }},
      {"nan_offset", "/@lees_edwards_offset", [](Checkpoint& c) { c.le_offset = kNaN; }},
      {"offset_past_L", "/@lees_edwards_offset", [](Checkpoint& c) { c.le_offset = 10; }},
      {"nan_box", "/@box_length", [](Checkpoint& c) { c.box_length = kNaN; }},
      {"negative_box", "/@box_length", [](Checkpoint& c) { c.box_length = -10; }},
      {"rng_short", "/rng_state", [](Checkpoint& c) { c.rng_state.pop_back(); }},
      {"rng_zero", "/rng_state", [](Checkpoint& c) { c.rng_state = {0, 0, 0, 0}; }},
      {"nan_spectrum", "/spectrum/blocks[1]", [](Checkpoint& c) { c.spectrum["blocks"][1] = kNaN; }},
      {"no_particles", "/@n_particles", [](Checkpoint& c) {
         Checkpoint e;
         e.box_length = 10;
         e.scalars = c.scalars;
         e.rng_state = c.rng_state;
         c = e;
       }},
  };
}

// The bare texts a user must never see: a standard-library exception that escaped unchecked.
void expect_no_bare_std_text(const std::string& m) {
  for (const char* bare : {"map::at", "unordered_map", "basic_string", "bad_alloc", "vector::", "stoi", "stod",
                           "out_of_range", "length_error"})
    EXPECT_EQ(m.find(bare), std::string::npos) << "bare '" << bare << "' in: " << m;
}

// `read` must throw a FileError naming the file and the field, without bare std:: text; 1 if it did.
int expect_file_error(const std::function<void()>& read, const std::string& file, const char* name, const char* field) {
  try {
    read();
    ADD_FAILURE() << name << ": read without an error";
  } catch (const FileError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(file), std::string::npos) << name << ": the file is not named: " << m;
    EXPECT_NE(m.find(field), std::string::npos) << name << ": '" << field << "' is not named: " << m;
    expect_no_bare_std_text(m);
    return 1;
  } catch (const std::exception& e) {
    ADD_FAILURE() << name << ": not a FileError: " << e.what();
  }
  return 0;
}

TEST_F(FileChecks, EveryCorruptedCheckpointIsAFileErrorNamingFileAndField) {
  const std::string good = path("good.h5");
  write_checkpoint(good, valid_checkpoint());
  ASSERT_NO_THROW(read_checkpoint_file(good));
  int cases = 0;
  for (const auto& k : checkpoint_corruptions()) {
    Checkpoint c = valid_checkpoint();
    k.apply(c);
    const std::string p = path(std::string("checkpoint_") + k.name + ".h5");
    write_checkpoint(p, c);  // the writer checks only lengths and names: a corrupted file on disk
    cases += expect_file_error([&] { read_checkpoint_file(p); }, p, k.name, k.field);
  }
  EXPECT_EQ(cases, int(checkpoint_corruptions().size()));
}

TEST_F(FileChecks, ABadCheckpointFallsBackToPrevAndTwoBadOnesAreOneFileError) {
  const std::string p = path("checkpoint.h5");
  Checkpoint c = valid_checkpoint();
  write_checkpoint(p, c);  // becomes .prev
  c.step = 200;
  c.x[3] = kNaN;
  write_checkpoint(p, c);
  std::string used;
  testing::internal::CaptureStderr();
  const Checkpoint back = read_checkpoint(p, &used);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(back.step, 100);
  EXPECT_EQ(used, prev_path(p));
  EXPECT_NE(err.find("/particles/x[3] = nan"), std::string::npos) << err;  // says why
  c.step = 300;
  write_checkpoint(p, c);  // now both are bad
  testing::internal::CaptureStderr();
  EXPECT_THROW(read_checkpoint(p), FileError);
  testing::internal::GetCapturedStderr();
}

TEST_F(FileChecks, EveryCorruptedSnapshotIsAFileErrorNamingFileAndField) {
  struct SnapCase {
    const char* name;
    const char* field;
    std::function<void(Snapshot&)> apply;
  };
  const std::vector<SnapCase> cases = {
      {"nan_x", "/particles/position[:, 0][2]", [](Snapshot& s) { s.x[2] = kNaN; }},
      {"y_past_L", "/particles/position[:, 1][0]", [](Snapshot& s) { s.y[0] = 11; }},
      {"nan_vy", "/particles/nonaffine_velocity[:, 1][3]", [](Snapshot& s) { s.vy[3] = kNaN; }},
      {"inf_spin", "/particles/spin[1]", [](Snapshot& s) { s.omega[1] = kInf; }},
      {"negative_diameter", "/particles/diameter[5]", [](Snapshot& s) { s.diameter[5] = -1; }},
      {"duplicate_id", "/particles/id[2]", [](Snapshot& s) { s.id[2] = s.id[1]; }},
      {"nan_box", "/@box_length", [](Snapshot& s) { s.box_length = kNaN; }},
      {"nan_offset", "/@lees_edwards_offset", [](Snapshot& s) { s.le_offset = kNaN; }},
      {"negative_step", "/@step", [](Snapshot& s) { s.step = -1; }},
  };
  ASSERT_NO_THROW({
    write_snapshot(path("good.h5"), valid_snapshot());
    read_snapshot(path("good.h5"));
  });
  for (const auto& k : cases) {
    Snapshot s = valid_snapshot();
    k.apply(s);
    const std::string p = path(std::string("snapshot_") + k.name + ".h5");
    write_snapshot(p, s);
    expect_file_error([&] { read_snapshot(p); }, p, k.name, k.field);
  }
}

TEST_F(FileChecks, ATimeSeriesWithAClockOutOfOrderOrNotFiniteIsAFileError) {
  TimeSeries ts({"step", "strain", "pressure"});
  ts.add_row({0, 0, kNaN});  // a NaN in an observable is allowed (sigma_xy / p without contacts)
  ts.add_row({50, 0.1, 1});
  write_timeseries(path("ok.h5"), ts);
  EXPECT_EQ(read_timeseries(path("ok.h5")).rows(), 2u);
  TimeSeries back = ts;
  back.add_row({40, 0.2, 1});
  write_timeseries(path("back.h5"), back);
  try {
    read_timeseries(path("back.h5"));
    ADD_FAILURE() << "a step going back was read";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/timeseries/step[2]"), std::string::npos) << e.what();
  }
  TimeSeries nan = ts;
  nan.add_row({100, kNaN, 1});
  write_timeseries(path("nan.h5"), nan);
  EXPECT_THROW(read_timeseries(path("nan.h5")), FileError);
}

// Through the command line: exit 2 and the field named, for the restart and the spectrum stage.
TEST_F(FileChecks, TheCommandLineSaysExit2ForACorruptedCheckpointOrSnapshot) {
  const fs::path run = dir_ / "run";
  const std::string deck = path("deck.toml");
  {
    std::ofstream(deck) << "[system]\nn_particles = 64\n[shear]\nrate = 2.5e-3\n[run]\ndt = 0.02\nsteps = 200\n"
                           "progress_seconds = 0\n[output]\ncheckpoint_every = 100\nsnapshot_every = 100\n";
  }
  auto r = test::cli(dir_, "run " + deck + " --out " + run.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.output;
  // both checkpoints with a NaN position: exit 2, no NaN run
  for (const char* name : {"checkpoint.h5", "checkpoint.h5.prev"}) {
    Checkpoint c = read_checkpoint_file((run / name).string());
    c.x[7] = kNaN;
    write_checkpoint(path("bad.h5"), c);
    fs::copy_file(path("bad.h5"), run / name, fs::copy_options::overwrite_existing);
    fs::remove(path("bad.h5"));
  }
  fs::remove(run / "run.complete");
  r = test::cli(dir_, "run " + deck + " --out " + run.string() + " --restart --quiet --set run.steps=300");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("/particles/x[7] = nan"), std::string::npos) << r.output;
  expect_no_bare_std_text(r.output);
  // a snapshot with a NaN velocity given to the spectrum stage: exit 2, no all-NaN E(k)
  const std::string snap = (run / "snapshot_000000200.h5").string();
  Snapshot s = read_snapshot(snap);
  s.vx[5] = kNaN;
  write_snapshot(path("bad_snapshot.h5"), s);
  r = test::cli(dir_, "spectrum " + path("bad_snapshot.h5") + " --out " + path("e.h5"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("nonaffine_velocity[:, 0][5] = nan"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(path("e.h5")));
}

}  // namespace
