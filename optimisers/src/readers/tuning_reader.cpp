#include "armtune/optimisers/readers/tuning_reader.hpp"

#include "armtune/config/fields.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/readers/parameter_space_reader.hpp"

namespace armtune {

TuningConfig read_tuning(const ConfigNode& node, int n) {
  TuningConfig t;
  string_to_law(node.string("law", law_names()), &t.law);
  t.optimizer = node.string("optimizer", optimizer_names());
  stop_fields().read(node, t.stop);
  t.threads = static_cast<std::size_t>(node.integer("threads", 0, static_cast<long>(kMaxThreads)));
  t.lanes = static_cast<int>(node.integer("lanes", 0, kMaxLanes));
  t.checkpoint_every = static_cast<std::size_t>(node.integer("checkpoint_every", 0, kMaxCheckpointEvery));
  aspso_fields().read(node.child("aspso"), t.settings.aspso, &node);
  pso_fields().read(node.child("pso"), t.settings.pso, &node);
  nlopt_fields().read(node.child("nlopt"), t.settings.nlopt);
  t.spaces = read_parameter_spaces(node, n);
  const auto it = t.spaces.find(t.law);
  if (it == t.spaces.end())
    node.fail("space", std::string("missing the space of tuning.law = \"") + law_to_string(t.law) + "\": add [[" +
                           node.key_path("space") + "." + law_to_string(t.law) + "]] entries");
  t.space = it->second;
  return t;
}

}  // namespace armtune
