// Issue 19, class 1: the stop rule and the peak do not depend on how often the series is sampled. The small
// bonded FCC block of test_compression_run.cpp, run through `rockdem run` with the default series interval
// and with measurement.series_interval = 1e-6 s (a row every few steps, which sees the stress overshoot when
// the platen starts): both stop on the post-peak rule after the peak, with the same UCS to 1 %.
#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kSource = ROCKDEM_SOURCE_DIR;
const std::string kBinary = ROCKDEM_BINARY;
const std::string kScene = kSource + "/tests/regression/scenes/small_fcc.toml";

nlohmann::json run(const std::string& name, const std::string& extra) {
  const fs::path out = fs::temp_directory_path() / ("rockdem_stop_rule_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(out);
  const std::string cmd = "'" + kBinary + "' run '" + kScene + "' --quiet --threads 1 --out '" + out.string() + "' " + extra;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  fs::remove_all(out);
  return j;
}

}  // namespace

TEST(RegressionStopRule, TheSeriesIntervalChangesNeitherTheStopNorTheUcs) {
  const nlohmann::json coarse = run("default", "");
  const nlohmann::json fine = run("fine", "--set measurement.series_interval=1e-6");
  ASSERT_FALSE(coarse.is_discarded());
  ASSERT_FALSE(fine.is_discarded());
  const double ucs_coarse = coarse["results"]["ucs_Pa"].get<double>(), ucs_fine = fine["results"]["ucs_Pa"].get<double>();
  EXPECT_NEAR(ucs_fine / ucs_coarse, 1.0, 0.01) << "UCS " << ucs_fine / 1e6 << " MPa with series_interval 1e-6 s, "
                                                << ucs_coarse / 1e6 << " MPa with the default";
  for (const auto* j : {&coarse, &fine}) {
    const std::string why = (*j)["run"]["stop_reason"].get<std::string>();
    EXPECT_NE(why.find("of the peak"), std::string::npos) << why;  // the post-peak rule, not the strain limit
    EXPECT_GT((*j)["results"]["breaks_before_peak"].get<double>(), 0.0);
    EXPECT_GT((*j)["results"]["breaks_total"].get<double>(), (*j)["results"]["breaks_before_peak"].get<double>());
  }
}
