#pragma once
// Progress line on stderr, only when stderr is a terminal (long runs; STYLE: no noise in logs).
#include <string>

#include "wflab/core/timer.hpp"

namespace wflab::cli {

class Progress {
 public:
  explicit Progress(bool enabled);
  /// Redraws at most every 0.2 s: "label k/K (p %) ... eta".
  void update(const std::string& label, long k, long total, const std::string& detail);
  void finish();

 private:
  bool enabled_;
  bool drawn_ = false;
  Stopwatch since_start_;
  double last_draw_ = -1.0;
};

}  // namespace wflab::cli
