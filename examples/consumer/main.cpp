// Uses armtune as a library: loads an experiment, runs the closed loop of its controller for
// one second and prints the joint-1 error and the cost terms.
#include <cstdio>
#include <string>

#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s CONFIG.toml\n", argv[0]);
    return 2;
  }
  armtune::LoadOptions options;
  options.overrides = {"scenario.horizon=1.0", "metrics.t_ss=0.5", "plant.kind=\"analytic\""};
  options.check_unknown = false;  // the file also has [tuning], read by the optimisers module
  const armtune::Experiment x = armtune::load_experiment(argv[1], options);
  armtune::ClosedLoop loop = x.make_loop();
  armtune::RunOptions run;
  run.record = true;
  const armtune::RunResult r = loop.run(x.selected(), run);
  std::printf("%s: %s, J = %.6g, joint-1 max|e| = %.3e rad\n", armtune::law_to_string(x.controller),
              armtune::run_status_to_string(r.status), r.J, r.metrics.empty() ? 0.0 : r.metrics[0].max_abs_e);
  return r.ok() ? 0 : 1;
}
