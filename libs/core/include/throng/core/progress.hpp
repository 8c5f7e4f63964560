#pragma once
// A progress bar on stderr, drawn only when stderr is a terminal and logging
// is not quiet; otherwise it does nothing. Safe to update from one thread.

#include <cstddef>
#include <string>
#include <utility>

#include "throng/core/timer.hpp"

namespace throng {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, std::string unit = "");
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done);
  // Text shown after the counts (e.g. "812 agents left"), from the next redraw on.
  void set_note(std::string note) { note_ = std::move(note); }
  void finish();
  bool active() const { return active_; }

 private:
  void draw(std::size_t done);
  std::string label_, unit_, note_;
  std::size_t total_;
  bool active_;
  bool finished_ = false;
  double last_draw_ = -1;
  Stopwatch watch_;
};

}  // namespace throng
