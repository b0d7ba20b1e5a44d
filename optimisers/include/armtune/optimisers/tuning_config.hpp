// The [tuning] table of an experiment config: the optimiser, its settings, the stopping rule
// and the parameter space (method.md §6.5, §7). Every value validated on load.
#pragma once

#include <map>
#include <string>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/toolkit/parameter_space.hpp"

namespace armtune {

struct TuningConfig {
  Law law = Law::rbf_iitsmc;  // the law whose parameters are tuned
  std::string optimizer;      // a name of optimizer_names()
  StopCriteria stop;
  OptimizerSettings settings;
  std::size_t threads = 0;  // 0 = every core
  int lanes = 0;  // SIMD lanes per thread (docs/lanes.md): 1 = scalar path, 0 = one vector of the widest target
  // `armtune tune` writes a swarm's checkpoint every this many iterations (0 = only when
  // interrupted), so a kill -9 loses at most that many (docs/cli.md). Does not change results.
  std::size_t checkpoint_every = 1;
  ParameterSpace space;                  // the space of `law` (one of `spaces`)
  std::map<Law, ParameterSpace> spaces;  // every [[tuning.space.<law>]] of the config
};

// Applies the command-line choices over a loaded config (empty/0 = keep); validates again.
void override_tuning(TuningConfig& t, const std::string& optimizer, std::size_t budget, long threads);

// Largest lane count a config or --lanes may ask for.
inline constexpr int kMaxLanes = 256;
// Largest tuning.checkpoint_every (the iteration cap's order of magnitude).
inline constexpr long kMaxCheckpointEvery = 100000000;
// The lane count of a command: --lanes (`flag`; -1 = not given) over the configured one; a given
// flag must be in [0, kMaxLanes] (ConfigError naming the flag).
int lanes_with_flag(int configured, long flag);
// --lanes over a loaded config: t.lanes = lanes_with_flag(t.lanes, lanes).
void override_lanes(TuningConfig& t, long lanes);

}  // namespace armtune
