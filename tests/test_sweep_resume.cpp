// Sweeps survive interruption: Ctrl-C keeps what was done, re-running resumes it, and the
// resumed table equals an uninterrupted one.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "test_support.hpp"

namespace pendular {
namespace {

using testing::run_pendular;
using testing::TempFile;

std::string data_rows(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  std::string out;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#') out += line + "\n";
  return out;
}

// A sweep slow enough to interrupt: fixed steps, easo, 2 default cases x 10 points.
const std::string slow_sweep =
    "sweep --models easo --stokes 0.5:12:10 --no-plot --threads 1 "
    "--set run.adaptive_time_step=false --out ";

/// Starts the slow sweep into `out` (stderr to `err`), sends SIG (INT, TERM) once its first
/// point is written, and returns "rc=STATUS" with the sweep's exit status.
std::string interrupt_slow_sweep(const std::filesystem::path& out, const std::filesystem::path& err,
                                 const std::string& sig) {
  return testing::run_once_written(std::string{PENDULAR_BINARY} + " " + slow_sweep + out.string() +
                                       " > /dev/null 2>" + err.string(),
                                   (out / "points").string() + "/*.csv",
                                   "kill -" + sig + " $pid; wait $pid; echo rc=$?")
      .output;
}

TEST(SweepResume, InterruptedSweepResumesToTheSameTable) {
  TempFile dir("unused", "");
  const auto out = dir.dir() / "interrupted";
  // Start the sweep, wait for its first finished point, then send SIGINT.
  const std::string rc = interrupt_slow_sweep(out, dir.dir() / "err.txt", "INT");
  std::ifstream err_in(dir.dir() / "err.txt");
  std::stringstream err;
  err << err_in.rdbuf();
  ASSERT_NE(rc.find("rc=130"), std::string::npos) << rc << err.str();
  EXPECT_NE(err.str().find("interrupted: "), std::string::npos) << err.str();
  EXPECT_NE(err.str().find("run the same command again to resume"), std::string::npos);

  const auto resumed = run_pendular(slow_sweep + out.string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed "), std::string::npos) << resumed.output;

  const auto fresh_dir = dir.dir() / "fresh";
  const auto fresh = run_pendular(slow_sweep + fresh_dir.string());
  ASSERT_EQ(fresh.exit_code, 0) << fresh.output;
  const std::string a = data_rows(out / "sweep.csv");
  EXPECT_EQ(a, data_rows(fresh_dir / "sweep.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 21);  // header + 20 points
}

TEST(SweepResume, SigtermKeepsTheFinishedPointsAsSigintDoes) {
  TempFile dir("unused", "");
  const auto out = dir.dir() / "terminated";
  const std::string rc = interrupt_slow_sweep(out, dir.dir() / "err.txt", "TERM");
  ASSERT_NE(rc.find("rc=143"), std::string::npos) << rc;
  const std::string rows = data_rows(out / "sweep.csv");
  EXPECT_GE(std::count(rows.begin(), rows.end(), '\n'), 2);  // the header and a point at least
}

TEST(SweepResume, ChangedParametersAreNotReused) {
  TempFile dir("unused", "");
  const std::string out = (dir.dir() / "s").string();
  const std::string base = "sweep --models davis-og --stokes 1:4:3 --no-plot --out " + out;
  ASSERT_EQ(run_pendular(base).exit_code, 0);
  const auto again = run_pendular(base);
  EXPECT_NE(again.output.find("resumed         6 of 6 points"), std::string::npos) << again.output;
  const auto changed = run_pendular(base + " --set model.min_gap_ratio=0.3");
  EXPECT_EQ(changed.output.find("resumed"), std::string::npos) << changed.output;
  const auto fresh = run_pendular(base + " --fresh");
  EXPECT_EQ(fresh.output.find("resumed"), std::string::npos) << fresh.output;
}

}  // namespace
}  // namespace pendular
