// Progress bar and log lines for `facetray build`.
#include "builder/progress.hpp"

#include <cmath>
#include <cstdio>

namespace facetray {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0.0) return "?";
  char buf[64];
  const long long t = std::llround(s);
  if (t < 60) std::snprintf(buf, sizeof buf, "%lld s", t);
  else if (t < 3600) std::snprintf(buf, sizeof buf, "%lld min %02lld s", t / 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%lld h %02lld min", t / 3600, (t % 3600) / 60);
  return buf;
}

namespace {

struct Rates {
  double percent, rate, eta;  // rate in grid nodes per second; NaN when unknown
};

Rates rates(const BuildProgress& p) {
  Rates r;
  r.percent = p.total ? 100.0 * static_cast<double>(p.done) / static_cast<double>(p.total) : 100.0;
  const double fresh = static_cast<double>(p.done - p.resumed);
  r.rate = fresh > 0.0 && p.elapsed_s > 0.0 ? fresh / p.elapsed_s : NAN;
  r.eta = std::isfinite(r.rate) ? static_cast<double>(p.total - p.done) / r.rate : NAN;
  return r;
}

std::string rate_text(double rate) {
  if (!std::isfinite(rate)) return "- dir/s";
  char buf[32];
  std::snprintf(buf, sizeof buf, rate >= 100.0 ? "%.0f dir/s" : "%.3g dir/s", rate);
  return buf;
}

}  // namespace

std::string progress_line(const BuildProgress& p) {
  const Rates r = rates(p);
  char head[96];
  std::snprintf(head, sizeof head, "build: %zu/%zu directions (%.1f%%), ", p.done, p.total, r.percent);
  return std::string(head) + rate_text(r.rate) + ", ETA " + (std::isfinite(r.eta) ? format_duration(r.eta) : "-");
}

ProgressPrinter::ProgressPrinter(std::ostream& out, bool tty, double line_interval_s)
    : out_(out), tty_(tty), line_interval_s_(line_interval_s) {}

void ProgressPrinter::operator()(const BuildProgress& p) {
  if (p.stopping && !announced_stop_) {
    announced_stop_ = true;
    out_ << (tty_ ? "\r\x1b[K" : "") << "build: stopping: finishing the directions in flight, then saving a checkpoint\n";
  }
  if (tty_) {
    if (!p.final && last_draw_s_ >= 0.0 && p.elapsed_s - last_draw_s_ < 0.09) return;  // ~10 redraws a second
    last_draw_s_ = p.elapsed_s;
    const Rates r = rates(p);
    constexpr int kWidth = 30;
    const int fill = static_cast<int>(kWidth * r.percent / 100.0);
    std::string bar(static_cast<size_t>(fill), '#');
    bar.append(static_cast<size_t>(kWidth - fill), '-');
    char head[96];
    std::snprintf(head, sizeof head, "\rbuild [%s] %zu/%zu (%.1f%%) ", bar.c_str(), p.done, p.total, r.percent);
    out_ << head << rate_text(r.rate) << "  ETA " << (std::isfinite(r.eta) ? format_duration(r.eta) : "-")
         << "  elapsed " << format_duration(p.elapsed_s) << "\x1b[K";
    if (p.final) out_ << "\n";
    out_.flush();
    return;
  }
  if (p.final || p.elapsed_s - last_line_s_ >= line_interval_s_) {
    last_line_s_ = p.elapsed_s;
    out_ << progress_line(p) << "\n";
    out_.flush();
  }
}

}  // namespace facetray
