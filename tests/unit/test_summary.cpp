// `sheardem summary RUN_DIR`: the means a GPU node's scene is judged by (scripts/gpu-check) without
// Python. A series whose means and block errors are known in closed form: a column alternating
// +1, -1 around 5 (every block of an even length has mean 5 exactly: se 0) and a linear ramp
// (10 blocks of equal length: the block means are equally spaced, se = h sqrt(55/6) / sqrt(90)
// with h the spacing of the block means), restricted to a strain window; a window with no row is
// refused naming the option.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "io/timeseries.hpp"
#include "support/cli.hpp"

namespace {
namespace fs = std::filesystem;
using sheardem::test::cli;

double value_of(const std::string& json, const std::string& column, const std::string& field) {
  const std::regex re("\"" + column + "\": \\{[^}]*\"" + field + "\": ([-0-9.eE+]+|null)");
  std::smatch m;
  if (!std::regex_search(json, m, re)) return std::nan("");
  return m[1] == "null" ? std::nan("") : std::stod(m[1]);
}

class Summary : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("sheardem_summary_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "run");
    sheardem::io::TimeSeries ts({"step", "strain", "alternating", "ramp"});
    for (int r = 0; r < 300; ++r) ts.add_row({double(r), 0.001 * r, 5.0 + (r % 2 ? -1.0 : 1.0), double(r)});
    ts.double_attrs["k_n"] = 0.5;
    sheardem::io::write_timeseries((dir_ / "run" / "timeseries.h5").string(), ts);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Summary, MeansAndBlockErrorsOverAStrainWindow) {
  // rows 100 .. 299 (strain 0.1 .. 0.299): 200 rows, 10 blocks of 20
  const auto r = cli(dir_, "summary " + (dir_ / "run").string() + " --from-strain 0.1");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\"rows_used\": 200"), std::string::npos) << r.output;
  EXPECT_DOUBLE_EQ(value_of(r.output, "alternating", "mean"), 5.0);
  EXPECT_DOUBLE_EQ(value_of(r.output, "alternating", "se"), 0.0);
  EXPECT_DOUBLE_EQ(value_of(r.output, "ramp", "mean"), 199.5);
  // block means 109.5, 129.5, ..., 289.5: spacing 20, sd = 20 sqrt(55/6), se = sd / sqrt(10)
  EXPECT_NEAR(value_of(r.output, "ramp", "se"), 20.0 * std::sqrt(55.0 / 6.0) / std::sqrt(10.0), 1e-9);
  EXPECT_DOUBLE_EQ(value_of(r.output, "ramp", "first"), 100.0);
  EXPECT_DOUBLE_EQ(value_of(r.output, "ramp", "final"), 299.0);
  EXPECT_NE(r.output.find("\"k_n\": 0.5"), std::string::npos) << r.output;
}

TEST_F(Summary, AWindowWithoutRowsOrAFolderWithoutSeriesIsRefused) {
  auto r = cli(dir_, "summary " + (dir_ / "run").string() + " --from-strain 5");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--from-strain"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 to 0.299"), std::string::npos) << r.output;
  r = cli(dir_, "summary " + dir_.string());  // no timeseries.h5 there
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("timeseries.h5"), std::string::npos) << r.output;
}

}  // namespace
