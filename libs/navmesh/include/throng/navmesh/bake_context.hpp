#pragma once
// One context object for the whole bake, passed to every stage: it collects
// per-stage timings and counts for the report. A default-constructed context
// records silently.

#include <map>
#include <string>
#include <vector>

#include "throng/core/timer.hpp"

namespace throng::navmesh {

class BakeContext {
 public:
  struct StageTime {
    std::string stage;
    double seconds = 0;
  };

  // Adds `seconds` to the stage's total (stages keep their first-seen order).
  void add_time(const std::string& stage, double seconds);
  // Sets a named count (e.g. "levels", "constrained_segments").
  void set_count(const std::string& name, double value) { counts_[name] = value; }
  void add_count(const std::string& name, double value) { counts_[name] += value; }
  double count(const std::string& name) const;

  const std::vector<StageTime>& times() const { return times_; }
  const std::map<std::string, double>& counts() const { return counts_; }

 private:
  std::vector<StageTime> times_;
  std::map<std::string, double> counts_;
};

// Times a scope into a stage of the context.
class StageTimer {
 public:
  StageTimer(BakeContext& context, std::string stage) : context_(context), stage_(std::move(stage)) {}
  ~StageTimer() { context_.add_time(stage_, watch_.seconds()); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  BakeContext& context_;
  std::string stage_;
  Stopwatch watch_;
};

}  // namespace throng::navmesh
