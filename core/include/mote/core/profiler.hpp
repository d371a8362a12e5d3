// Per-label launch timers: every parallel launch carries a label ("hydro::density") whose wall time
// is accumulated here and printed at the end of a run. One Profiler per run (no global state).
#pragma once
#include <chrono>
#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>

namespace mote {

class Profiler {
 public:
  struct Entry {
    double seconds = 0.0;
    std::int64_t calls = 0;
  };
  void add(const char* label, double seconds) {
    Entry& e = entries_[label];
    e.seconds += seconds;
    ++e.calls;
  }
  const std::map<std::string, Entry>& entries() const { return entries_; }
  double seconds(const std::string& label) const {
    auto it = entries_.find(label);
    return it == entries_.end() ? 0.0 : it->second.seconds;
  }
  void clear() { entries_.clear(); }
  // Table sorted by total time, with share of the sum of all labels.
  void print(std::ostream& os) const;

 private:
  std::map<std::string, Entry> entries_;
};

// Times a scope and adds it to a profiler under a label (no-op when profiler is null).
class ScopedTimer {
 public:
  ScopedTimer(Profiler* p, const char* label)
      : p_(p), label_(label), t0_(std::chrono::steady_clock::now()) {}
  ~ScopedTimer() {
    if (p_) {
      std::chrono::duration<double> dt = std::chrono::steady_clock::now() - t0_;
      p_->add(label_, dt.count());
    }
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  Profiler* p_;
  const char* label_;
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace mote
