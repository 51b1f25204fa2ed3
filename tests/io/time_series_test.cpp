// The <out>.csv time series (docs/design.md §4.4): a header naming each column with its unit,
// values that read back exactly, and rows that survive a checkpoint so that a resumed
// run writes the same CSV as an uninterrupted one.
#include "io/time_series.hpp"

#include "io/checkpoint.hpp"
#include "io_test_util.hpp"

#include <bit>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

namespace gouge {
namespace {

using test::expect_user_error;
using test::ScratchDir;

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);)
    lines.push_back(line);
  return lines;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> v;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');)
    v.push_back(std::strtod(cell.c_str(), nullptr));
  return v;
}

TimeSeries sample_series() {
  TimeSeries ts({{"step", "1"}, {"shear_stress", "Pa"}, {"porosity", "1"}});
  ts.add_row({0, 1.0 / 3.0, 0.41});
  ts.add_row({1000, 3.2e6 + 0.123456789, -0.0});
  ts.add_row({2000, 1e-300, std::numeric_limits<double>::denorm_min()});
  return ts;
}

// Why: the header is the contract users plot against, and %.17g must give back every
// value exactly (strtod of the text is the same double).
TEST(TimeSeries, CsvHeaderAndValues) {
  ScratchDir dir;
  const TimeSeries ts = sample_series();
  const std::string path = dir.file("out.csv");
  ts.write_csv(path);
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "step [1],shear_stress [Pa],porosity [1]");
  EXPECT_EQ(lines[1], "0,0.33333333333333331,0.40999999999999998");
  for (std::size_t r = 0; r < ts.rows(); ++r) {
    const std::vector<double> v = parse_row(lines[r + 1]);
    ASSERT_EQ(v.size(), 3u) << lines[r + 1];
    for (std::size_t c = 0; c < 3; ++c)
      EXPECT_EQ(std::bit_cast<std::uint64_t>(v[c]),
                std::bit_cast<std::uint64_t>(ts.data()[r * 3 + c]))
          << "row " << r << " column " << c;
  }
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"}); // no temp file left
}

// Why: at() is how stages read their own series back (e.g. the steady-state mean).
TEST(TimeSeries, AccessByName) {
  const TimeSeries ts = sample_series();
  EXPECT_EQ(ts.rows(), 3u);
  EXPECT_EQ(ts.at(1, "step"), 1000.0);
  EXPECT_EQ(ts.at(0, "porosity"), 0.41);
  EXPECT_THROW(ts.at(0, "nope"), std::out_of_range);
  EXPECT_THROW(ts.at(3, "step"), std::out_of_range);
  TimeSeries copy = ts;
  EXPECT_THROW(copy.add_row({1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(copy.rows(), 3u);
}

// Why: a CSV write into a missing folder must fail with the path and leave nothing;
// rewriting a CSV replaces it whole.
TEST(TimeSeries, CsvWriteIsAtomic) {
  ScratchDir dir;
  const std::string bad = (dir.path() / "missing" / "out.csv").string();
  expect_user_error([&] { sample_series().write_csv(bad); }, {bad + ": cannot write"});
  EXPECT_TRUE(dir.entries().empty());

  const std::string path = dir.file("out.csv");
  sample_series().write_csv(path);
  TimeSeries shorter(std::vector<Column>{{"step", "1"}});
  shorter.add_row({7});
  shorter.write_csv(path);
  EXPECT_EQ(read_all(path), "step [1]\n7\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"out.csv"});
}

// Why: a resumed run restores its rows from the checkpoint; the CSV it then writes must be
// byte-identical to the one the interrupted run would have written.
TEST(TimeSeries, SaveRestoreThroughCheckpoint) {
  ScratchDir dir;
  const TimeSeries ts = sample_series();
  Scene scene;
  scene.plates[kTop].position.y() = 1e-3; // a valid (empty) state: the top plate above
  ts.save(scene);
  CheckpointInfo info;
  info.stage = "shear";
  write_checkpoint(dir.file("run.h5"), scene, info);
  const Scene back = read_checkpoint(dir.file("run.h5"), nullptr, {"shear"});

  TimeSeries resumed({{"step", "1"}, {"shear_stress", "Pa"}, {"porosity", "1"}});
  resumed.restore(back);
  ASSERT_EQ(resumed.rows(), ts.rows());
  ts.write_csv(dir.file("a.csv"));
  resumed.write_csv(dir.file("b.csv"));
  EXPECT_EQ(read_all(dir.file("a.csv")), read_all(dir.file("b.csv")));

  // An empty series (a run interrupted before its first row) round-trips too.
  TimeSeries empty({{"step", "1"}, {"x", "m"}});
  Scene s2;
  s2.plates[kTop].position.y() = 1e-3;
  empty.save(s2);
  write_checkpoint(dir.file("e.h5"), s2, info);
  TimeSeries empty_back({{"step", "1"}, {"x", "m"}});
  empty_back.add_row({1, 2});
  empty_back.restore(read_checkpoint(dir.file("e.h5"), nullptr, {}));
  EXPECT_EQ(empty_back.rows(), 0u);
}

// Why: restoring rows of another layout would silently shift every column.
TEST(TimeSeries, RestoreWithOtherColumnsIsUserError) {
  Scene scene;
  sample_series().save(scene);
  TimeSeries fewer({{"step", "1"}, {"shear_stress", "Pa"}});
  expect_user_error([&] { fewer.restore(scene); }, {"time series", "3 columns"});
  EXPECT_EQ(fewer.rows(), 0u);
  TimeSeries renamed({{"step", "1"}, {"normal_stress", "Pa"}, {"porosity", "1"}});
  expect_user_error([&] { renamed.restore(scene); }, {"time series", "normal_stress"});
  TimeSeries fresh(std::vector<Column>{{"step", "1"}});
  expect_user_error([&] { fresh.restore(Scene{}); }, {"time series"});
}

// Why: a wall-clock column (inject's fluid_solve_time) differs between two runs of the same
// bits; it is saved apart (/time_series/wall_clock, which gouge-compare leaves out), so the
// simulated rows agree, and a resumed run still writes every column of the CSV.
TEST(TimeSeries, WallClockColumnsAreSavedApart) {
  TimeSeries ts({{"step", "1"}, {"solve_time", "s", true}, {"p", "Pa"}});
  ts.add_row({1, 0.25, 10});
  ts.add_row({2, 0.5, 20});
  Scene scene;
  ts.save(scene);
  const auto& g = scene.state.at("time_series");
  EXPECT_EQ(g.at("rows").columns, 2u);
  EXPECT_EQ(g.at("rows").real, (std::vector<double>{1, 10, 2, 20}));
  EXPECT_EQ(g.at("wall_clock").columns, 1u);
  EXPECT_EQ(g.at("wall_clock").real, (std::vector<double>{0.25, 0.5}));
  TimeSeries back({{"step", "1"}, {"solve_time", "s", true}, {"p", "Pa"}});
  back.restore(scene);
  EXPECT_EQ(back.data(), ts.data());
}

} // namespace
} // namespace gouge
