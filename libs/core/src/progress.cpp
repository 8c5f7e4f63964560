#include "throng/core/progress.hpp"

#include "throng/core/log.hpp"

#include <cstdio>
#include <unistd.h>

namespace throng {

ProgressBar::ProgressBar(std::string label, std::size_t total, std::string unit)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      active_(isatty(STDERR_FILENO) == 1 && log::level() != log::Level::quiet &&
              static_cast<int>(log::level()) >= static_cast<int>(log::Level::warning)) {}

// Left early (an exception, say): end the line as it is, without claiming 100 %.
ProgressBar::~ProgressBar() {
  if (active_ && !finished_ && last_draw_ >= 0) std::fputc('\n', stderr);
}

void ProgressBar::update(std::size_t done) {
  if (!active_ || finished_) return;
  const double now = watch_.seconds();
  if (now - last_draw_ < 0.1 && done < total_) return;  // at most 10 redraws a second
  last_draw_ = now;
  draw(done);
}

void ProgressBar::draw(std::size_t done) {
  constexpr int width = 30;
  const double fraction = total_ ? static_cast<double>(done) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(fraction * width + 0.5);
  const double elapsed = watch_.seconds();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0;
  std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %zu/%zu", label_.c_str(), filled, "##############################",
               width - filled, "", static_cast<int>(fraction * 100), done, total_);
  if (!unit_.empty()) std::fprintf(stderr, " %.1f %s/s", rate, unit_.c_str());
  if (fraction > 0 && fraction < 1) std::fprintf(stderr, " eta %.0fs", elapsed * (1 - fraction) / fraction);
  if (!note_.empty()) std::fprintf(stderr, " %s", note_.c_str());
  std::fprintf(stderr, "\033[K");
  std::fflush(stderr);
}

void ProgressBar::finish() {
  if (!active_ || finished_) return;
  finished_ = true;
  draw(total_);
  std::fputc('\n', stderr);
}

}  // namespace throng
