// The points of `armtune sweep-boundary` as a job list (job_list.hpp), for --mpi, --shard and
// resuming: job k simulates point k and writes <out>/points/<k>/point.json (its status, J,
// every per-joint metric at round-trip precision, its wall time, the run's fingerprint). The
// summary (sweep.csv, fit.json, fit.md, record.json) is then built from those files with the
// same code as a one-process sweep, so it has the same bytes (wall times aside).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "armtune/analysis/boundary_sweep.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "job_list.hpp"

namespace armtune::cli {

// What decides a sweep's points: the config as loaded (without base, [study], [sweep_weights],
// [sweep_boundary]), the plant, the law, the params file's text, and param, span, points (the
// fit settings and the thread count do not change the points).
nlohmann::json sweep_point_settings(const Experiment& x, const BoundarySweepSettings& s,
                                    const std::string& params_file);

class SweepPointJobs : public JobList {
 public:
  // x must outlive the list; `plan` from plan_boundary_sweep(x, settings).
  SweepPointJobs(const Experiment& x, BoundarySweepPlan plan, std::string out, std::string fingerprint);
  std::size_t size() const override { return plan_.sweep.points.size(); }
  std::string dir(std::size_t k) const override { return out_ + "/points/" + std::to_string(k); }
  std::string label(std::size_t k) const override;
  bool finished(std::size_t k) const override;
  JobResult run(std::size_t k) const override;
  const char* noun() const override { return "points"; }

  // The sweep with every point's results read back from disk (all must be finished);
  // threads_used as given (what a one-process sweep would report).
  BoundarySweep read_back(int threads_used) const;

 private:
  const Experiment& x_;
  BoundarySweepPlan plan_;
  std::string out_, fingerprint_;
};

}  // namespace armtune::cli
