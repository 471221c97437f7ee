#pragma once
// Build progress for people: a redrawn bar with rate and ETA on a terminal, plain periodic lines in logs.
#include <ostream>
#include <string>

#include "builder/build.hpp"

namespace facetray {

// "56 s", "12 min 03 s", "2 h 05 min"; "?" when not finite or negative.
std::string format_duration(double seconds);

// "build: 12000/65341 directions (18.4%), 950 dir/s, ETA 56 s". The rate counts only this run's directions
// (resumed ones came for free); until one is finished the rate and ETA read "-".
std::string progress_line(const BuildProgress& p);

class ProgressPrinter {
 public:
  // tty: redraw one line in place (at most ~10 times a second); otherwise a plain line every line_interval_s.
  ProgressPrinter(std::ostream& out, bool tty, double line_interval_s = 5.0);
  void operator()(const BuildProgress& p);

 private:
  std::ostream& out_;
  bool tty_;
  double line_interval_s_;
  double last_line_s_ = 0.0;
  double last_draw_s_ = -1.0;
  bool announced_stop_ = false;
};

}  // namespace facetray
