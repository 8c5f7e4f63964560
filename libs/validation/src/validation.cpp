#include "throng/validation/validation.hpp"

#include "throng/core/error.hpp"
#include "throng/validation/scene_trace.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace throng::validation {

Context::Context(const ValidateOptions& options) : options_(options) {}
Context::~Context() = default;

const PreparedScene& Context::scene(const std::string& file_name) {
  auto it = scenes_.find(file_name);
  if (it == scenes_.end()) {
    const std::filesystem::path file = options_.scenes_dir / file_name;
    if (!std::filesystem::exists(file)) throw InputError(file, "validation scene not found");
    it = scenes_.emplace(file_name, std::make_unique<PreparedScene>(prepare_scene(file, options_.cache_dir))).first;
  }
  return *it->second;
}

std::filesystem::path Context::plot_path(const std::string& name) const { return std::filesystem::path("plots") / name; }

std::string fixed(double value, int digits) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, value);
  return text;
}

const std::vector<TestInfo>& all_tests() {
  static const std::vector<TestInfo> tests = {
      {"rimea-1", {"1", "rimea-01", "corridor"}, "corridor speed", test_corridor_speed},
      {"rimea-4", {"4", "rimea-04", "fundamental-diagram"}, "fundamental diagram", test_fundamental_diagram},
      {"rimea-6", {"6", "rimea-06", "corner"}, "corner", test_corner},
      {"rimea-7", {"7", "rimea-07", "demographics"}, "demographics", test_demographics},
      {"rimea-10", {"10", "exit-allocation"}, "exit allocation", test_exit_allocation},
      {"rimea-11", {"11", "exit-choice"}, "exit choice", test_exit_choice},
      {"rimea-12", {"12", "bottleneck"}, "bottleneck", test_bottleneck},
      {"door-flow", {"door", "doors"}, "door flow", test_door_flow},
      {"counterflow", {"counter", "bidirectional"}, "counterflow", test_counterflow},
  };
  return tests;
}

const TestInfo* find_test(const std::string& name) {
  for (const TestInfo& t : all_tests())
    if (t.id == name || std::find(t.aliases.begin(), t.aliases.end(), name) != t.aliases.end()) return &t;
  return nullptr;
}

namespace {

void check_writable(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir / "plots", ec);
  const std::filesystem::path probe = dir / ".throng-write-test";
  std::ofstream out(probe);
  if (ec || !out) throw InputError(dir, "cannot write the report here" + (ec ? ": " + ec.message() : std::string()));
  out.close();
  std::filesystem::remove(probe, ec);
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw InputError(path, "cannot write");
}

std::string report_markdown(const std::vector<TestResult>& results, const ValidateOptions& o) {
  std::string md = "# Throng validation report\n\nSeeds 1-" + std::to_string(o.seeds) +
                   "; RiMEA 3.0 component tests and the door-flow measurement. Criteria and what each\n"
                   "measures: docs/validation.md.\n\n| test | model | measured | criterion | result |\n| --- | --- | --- | --- | --- |\n";
  for (const TestResult& r : results)
    md += "| " + r.id + " " + r.title + " | " + r.model + " | " + r.measured + " | " + r.criterion + " | " +
          (r.pass ? "PASS" : "**FAIL**") + " |\n";
  md += "\n";
  for (const TestResult& r : results)
    for (const auto& p : r.plots) md += "![" + r.id + " " + r.model + "](" + p.generic_string() + ")\n";
  return md;
}

nlohmann::json report_json(const std::vector<TestResult>& results, const ValidateOptions& o) {
  nlohmann::json j;
  j["seeds"] = o.seeds;
  j["results"] = nlohmann::json::array();
  for (const TestResult& r : results) {
    nlohmann::json t;
    t["test"] = r.id;
    t["title"] = r.title;
    t["model"] = r.model;
    t["measured"] = r.measured;
    t["criterion"] = r.criterion;
    t["pass"] = r.pass;
    t["figures"] = r.figures;
    t["per_seed"] = r.per_seed;
    std::vector<std::string> plots;
    for (const auto& p : r.plots) plots.push_back(p.generic_string());
    t["plots"] = plots;
    j["results"].push_back(std::move(t));
  }
  return j;
}

}  // namespace

std::vector<TestResult> run_validation(const ValidateOptions& options) {
  if (options.seeds < 1) throw std::invalid_argument("--seeds: must be at least 1");
  std::vector<const TestInfo*> tests;
  for (const std::string& name : options.tests) {
    const TestInfo* t = find_test(name);
    if (!t) throw std::invalid_argument("unknown test '" + name + "'");
    if (std::find(tests.begin(), tests.end(), t) == tests.end()) tests.push_back(t);
  }
  if (tests.empty())
    for (const TestInfo& t : all_tests()) tests.push_back(&t);
  std::vector<crowd::LocalModel> models = options.models;
  if (models.empty())
    models = {crowd::LocalModel::clearpath1, crowd::LocalModel::clearpath2, crowd::LocalModel::orca,
              crowd::LocalModel::reactive};
  check_writable(options.out_dir);

  Context context(options);
  std::vector<TestResult> results;
  for (const TestInfo* t : tests)
    for (const crowd::LocalModel m : models) results.push_back(t->run(context, m));
  write_file(options.out_dir / "report.json", report_json(results, options).dump(2) + "\n");
  write_file(options.out_dir / "report.md", report_markdown(results, options));
  return results;
}

std::string results_table(const std::vector<TestResult>& results) {
  std::size_t w_test = 4, w_model = 5, w_measured = 8;
  for (const TestResult& r : results) {
    w_test = std::max(w_test, r.id.size() + 1 + r.title.size());
    w_model = std::max(w_model, r.model.size());
    w_measured = std::min<std::size_t>(std::max(w_measured, r.measured.size()), 90);
  }
  const auto pad = [](std::string s, std::size_t w) {
    s.resize(std::max(s.size(), w), ' ');
    return s;
  };
  std::string out = pad("test", w_test) + "  " + pad("model", w_model) + "  " + pad("measured", w_measured) +
                    "  result  criterion\n";
  for (const TestResult& r : results)
    out += pad(r.id + " " + r.title, w_test) + "  " + pad(r.model, w_model) + "  " + pad(r.measured, w_measured) + "  " +
           (r.pass ? "PASS  " : "FAIL  ") + "  " + r.criterion + "\n";
  return out;
}

}  // namespace throng::validation
