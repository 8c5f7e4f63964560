#pragma once
// `throng validate`: the RiMEA 3.0 component tests (1, 4, 6, 7, 10, 11, 12)
// and the door-flow measurement, each run over several seeds for each local
// model and judged against its criterion (../docs/validation.md).

#include "throng/crowd/avoidance.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace throng::validation {

struct PreparedScene;

// One test judged for one local model.
struct TestResult {
  std::string id;         // "rimea-1"
  std::string title;      // "corridor speed"
  std::string model;      // "clearpath1"
  std::string measured;   // what was measured, in words and figures
  std::string criterion;  // what passing means
  bool pass = false;
  std::vector<std::filesystem::path> plots;  // relative to the output directory
  std::map<std::string, double> figures;     // the numbers behind `measured`, for report.json
  std::map<std::string, std::vector<double>> per_seed;
};

struct ValidateOptions {
  std::vector<std::string> tests;          // ids; empty: all
  std::vector<crowd::LocalModel> models;   // empty: all four
  int seeds = 10;                          // [Limit: >= 1] seeds 1..N
  std::filesystem::path out_dir;           // report.json, report.md, plots/
  std::filesystem::path scenes_dir;        // scenes/validation
  std::filesystem::path cache_dir;         // baked navmeshes
  int threads = 0;                         // per simulation; 0: every core
  std::function<void(const std::string&)> progress;  // one line per run (may be empty)
};

// Shared by the tests of one `throng validate`: prepared scenes, options.
class Context {
 public:
  explicit Context(const ValidateOptions& options);
  ~Context();
  const ValidateOptions& options() const { return options_; }
  // The scene file in scenes_dir, read and its world prepared once.
  const PreparedScene& scene(const std::string& file_name);
  void progress(const std::string& line) const {
    if (options_.progress) options_.progress(line);
  }
  std::filesystem::path plot_path(const std::string& name) const;  // under out_dir/plots, relative

 private:
  ValidateOptions options_;
  std::map<std::string, std::unique_ptr<PreparedScene>> scenes_;
};

using TestRunner = std::function<TestResult(Context&, crowd::LocalModel)>;

struct TestInfo {
  std::string id;
  std::vector<std::string> aliases;  // "1", "rimea-01", ...
  std::string title;
  TestRunner run;
};

// Every test, in report order.
const std::vector<TestInfo>& all_tests();
// The test an id or alias names; nullptr when none.
const TestInfo* find_test(const std::string& name);

// Runs the selected tests × models; writes report.json, report.md and the
// plots into out_dir. Throws InputError when out_dir cannot be written or a
// scene is missing; std::invalid_argument for an unknown test or seeds < 1.
std::vector<TestResult> run_validation(const ValidateOptions& options);

// The table `throng validate` prints.
std::string results_table(const std::vector<TestResult>& results);

// Individual tests (tests_*.cpp).
TestResult test_corridor_speed(Context& context, crowd::LocalModel model);       // RiMEA 1
TestResult test_fundamental_diagram(Context& context, crowd::LocalModel model);  // RiMEA 4
TestResult test_corner(Context& context, crowd::LocalModel model);               // RiMEA 6
TestResult test_demographics(Context& context, crowd::LocalModel model);         // RiMEA 7
TestResult test_exit_allocation(Context& context, crowd::LocalModel model);      // RiMEA 10
TestResult test_exit_choice(Context& context, crowd::LocalModel model);          // RiMEA 11
TestResult test_bottleneck(Context& context, crowd::LocalModel model);           // RiMEA 12
TestResult test_door_flow(Context& context, crowd::LocalModel model);
TestResult test_counterflow(Context& context, crowd::LocalModel model);

// "30.1" with `digits` decimals.
std::string fixed(double value, int digits);

}  // namespace throng::validation
