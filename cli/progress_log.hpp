// progress.jsonl: the live log of a tuning run, one JSON object per optimiser iteration, appended
// and flushed as soon as the iteration's record is complete, so `tail -f` or a notebook
// (pandas.read_json(path, lines=True)) can follow a long run. It observes the optimiser through
// the per-iteration callback every optimiser calls (optimizer.hpp), so every command that tunes
// (tune, study, sweep-weights, benchmark) can attach one. Every field but elapsed_s is a
// function of the seed and settings alone, identical at any thread count.
#pragma once

#include <cstdio>
#include <string>

#include "armtune/optimisers/optimizer.hpp"

namespace armtune::cli {

// One line (no newline) for record r: {"iteration", "evaluations", "best", "mean", "diversity",
// "state", "w", "c1", "c2", "mutated", "elapsed_s"}; quantities an optimiser does not have
// (kNotApplicable, state "-") are null. Numbers in shortest round-trip form.
std::string progress_json_line(const IterationRecord& r);

class ProgressLog {
 public:
  // Opens `path` (its directory created if needed), emptied unless `append`. Throws
  // std::runtime_error when it cannot be opened.
  explicit ProgressLog(const std::string& path, bool append = false);
  ~ProgressLog();
  ProgressLog(const ProgressLog&) = delete;
  ProgressLog& operator=(const ProgressLog&) = delete;

  // Appends r's line and flushes it to the file.
  void write(const IterationRecord& r);
  // An IterationCallback that writes to this log (which must outlive it).
  IterationCallback observer() {
    return [this](const IterationRecord& r) { write(r); };
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace armtune::cli
