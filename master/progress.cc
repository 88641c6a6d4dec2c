#include "master/progress.h"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/logging.h"

namespace molecube {

namespace {

std::string HoursMinutesSeconds(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7)
    return "--:--";
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

Progress::Progress(bool live, int generations, int population, int kept, int trials)
    : live_(live),
      generations_(generations),
      population_(population),
      kept_(kept),
      trials_(trials) {}

void Progress::Update(int generation, const DispatchProgress& now) {
  if (!live_)
    return;
  MutexLock lock(mutex_);
  const double rate = now.per_second > 0 ? now.per_second : rate_;
  const int left_in_generation = now.total - now.done;
  const int generations_after = std::max(0, generations_ - generation - 1);
  const double eta =
      rate > 0 ? (left_in_generation + generations_after * (population_ - kept_) * trials_) / rate
               : -1;
  const std::string best = best_ ? fmt::format("{:.3f}", *best_) : "-";
  std::fprintf(stderr,
               "\r\x1b[Kgeneration %d/%d  %d/%d simulations  %.1f/s  ETA %s  %d worker(s)  best %s",
               generation, generations_, now.done, now.total, now.per_second,
               HoursMinutesSeconds(eta).c_str(), now.workers, best.c_str());
  std::fflush(stderr);
  drawn_ = true;
  SetLiveLineDrawn(true);
}

void Progress::Clear() {
  MutexLock lock(mutex_);
  ClearLocked();
}

void Progress::ClearLocked() {
  if (!drawn_)
    return;
  std::fprintf(stderr, "\r\x1b[K");
  std::fflush(stderr);
  drawn_ = false;
  SetLiveLineDrawn(false);
}

void Progress::GenerationDone(const GenerationStats& s, const DispatchTotals& totals,
                              double wall_seconds) {
  MutexLock lock(mutex_);
  ClearLocked();
  best_ = s.ok > 0 ? std::optional<double>(s.best) : best_;
  const int64_t simulations = totals.simulations - simulations_before_;
  const int64_t requeued = totals.scheduler.requeued - requeued_before_;
  simulations_before_ = totals.simulations;
  requeued_before_ = totals.scheduler.requeued;
  if (wall_seconds > 0 && simulations > 0)
    rate_ = static_cast<double>(simulations) / wall_seconds;
  spdlog::info(
      "generation {:>3}: best {:8.3f}  mean {:8.3f}  median {:8.3f}  best has {} modules  "
      "{} simulated  {} kept  {} requeued  {} unstable  {} invalid  {:.1f} s",
      s.generation, s.best, s.mean, s.median, s.best_modules, simulations, s.elites_reused,
      requeued, s.unstable, s.invalid, wall_seconds);
}

}  // namespace molecube
