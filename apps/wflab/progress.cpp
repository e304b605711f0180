#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace wflab::cli {

Progress::Progress(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO) == 1) {}

void Progress::update(const std::string& label, long k, long total, const std::string& detail) {
  if (!enabled_) return;
  const double now = since_start_.seconds();
  if (k != total && now - last_draw_ < 0.2) return;
  last_draw_ = now;
  const double frac = total > 0 ? static_cast<double>(k) / static_cast<double>(total) : 1.0;
  const double eta = frac > 0 ? now * (1.0 - frac) / frac : 0.0;
  std::fprintf(stderr, "\r\033[K%s %ld/%ld (%.0f %%) %s, eta %.0f s", label.c_str(), k, total,
               100.0 * frac, detail.c_str(), eta);
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace wflab::cli
