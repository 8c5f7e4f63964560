// End-to-end tests of `throng validate`: the fast subset CTest runs for the
// default model (RiMEA 1, 6, 7, 10 must pass; 4 within its tolerance on one
// seed), the same report for the same seeds, and bad input.
#include "expect_error.hpp"
#include "model_files.hpp"
#include "run_program.hpp"

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <unistd.h>

namespace throng::test {
namespace {

RunResult throng(const std::vector<std::string>& args) { return run_program(THRONG_EXE, args); }

const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = scratch_dir("validate_" + std::to_string(getpid()));
  return dir;
}

nlohmann::json report(const std::filesystem::path& dir) {
  std::ifstream in(dir / "report.json");
  EXPECT_TRUE(in) << dir;
  return nlohmann::json::parse(in);
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

RunResult validate(const std::filesystem::path& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {"-q", "validate", "-o", out.string(), "--cache", (work_dir() / "cache").string()};
  args.insert(args.end(), extra.begin(), extra.end());
  return throng(args);
}

TEST(Validate, DefaultModelPassesTheComponentTests) {
  const std::filesystem::path out = work_dir() / "quick";
  const RunResult r = validate(out, {"1", "6", "7", "10", "--seeds", "2", "--model", "clearpath1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = report(out);
  ASSERT_EQ(j["results"].size(), 4u);
  for (const auto& t : j["results"]) {
    EXPECT_TRUE(t["pass"].get<bool>()) << t["test"] << ": " << t["measured"];
    for (const auto& plot : t["plots"]) EXPECT_TRUE(std::filesystem::exists(out / plot.get<std::string>())) << plot;
  }
  EXPECT_NE(read_all(out / "report.md").find("| rimea-1 corridor speed | clearpath1 |"), std::string::npos);
}

// The default model gets everyone through a 2 m corridor at every fraction
// against, without a single overlap.
TEST(Validate, DefaultModelFlowsInCounterflowWithoutOverlaps) {
  const std::filesystem::path out = work_dir() / "counterflow";
  const RunResult r = validate(out, {"counterflow", "--seeds", "2", "--model", "clearpath1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json t = report(out)["results"][0];
  EXPECT_TRUE(t["pass"].get<bool>()) << t["measured"];
  EXPECT_EQ(t["figures"]["out_percent_min"].get<double>(), 100.0);
  EXPECT_EQ(t["figures"]["overlap_steps"].get<double>(), 0.0);
}

TEST(Validate, FundamentalDiagramWithinToleranceForTheDefaultModel) {
  const std::filesystem::path out = work_dir() / "fd";
  const RunResult r = validate(out, {"4", "--seeds", "1", "--model", "clearpath1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json t = report(out)["results"][0];
  EXPECT_TRUE(t["pass"].get<bool>()) << t["measured"];
  EXPECT_LE(t["figures"]["max_deviation_rho_le_3"].get<double>(), 0.15);
}

TEST(Validate, SameSeedsSameReport) {
  const std::filesystem::path a = work_dir() / "same-a", b = work_dir() / "same-b";
  ASSERT_EQ(validate(a, {"7", "12", "--seeds", "2", "--model", "clearpath1"}).exit_code, 0);
  ASSERT_EQ(validate(b, {"7", "12", "--seeds", "2", "--model", "clearpath1", "--threads", "1"}).exit_code, 0);
  EXPECT_EQ(read_all(a / "report.json"), read_all(b / "report.json"));
}

TEST(Validate, BadInputIsOneErrorLine) {
  expect_one_error(validate(work_dir() / "bad", {"rimea-99"}), 2, "rimea-99");
  expect_one_error(validate(work_dir() / "bad", {"--seeds", "0"}), 2, "--seeds");
  expect_one_error(validate(work_dir() / "bad", {"1", "--model", "sfm"}), 2, "--model");
  std::ofstream(work_dir() / "a-file") << "x\n";
  expect_one_error(validate(work_dir() / "a-file" / "out", {"1", "--seeds", "1"}), 1, "cannot write");
}

}  // namespace
}  // namespace throng::test
