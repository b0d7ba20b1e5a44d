#include "armtune/optimisers/readers/tuning_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "armtune/toolkit/readers/parameter_space_reader.hpp"

namespace armtune {

namespace {

std::size_t size_value(const ConfigNode& n, const std::string& key, long lo, long hi) {
  return static_cast<std::size_t>(n.integer(key, lo, hi));
}

// Runs a settings struct's own validate() and turns its message into a ConfigError naming the
// file and the [tuning.*] table.
template <typename S>
void validated(const S& s, const ConfigNode& where) {
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(where.file() + ": tuning." + e.what());
  }
}

}  // namespace

TuningConfig read_tuning(const ConfigNode& node, int n) {
  TuningConfig t;
  string_to_law(node.string("law", law_names()), &t.law);
  const std::vector<std::string> names = optimizer_names();
  t.optimizer = node.string("optimizer", names);
  t.stop.max_evaluations = size_value(node, "budget", 1, 100000000);
  t.stop.max_iterations =
      node.has("iterations") ? size_value(node, "iterations", 1, 100000000) : std::numeric_limits<std::size_t>::max();
  t.stop.stall_iterations = size_value(node, "stall_iterations", 0, 100000000);
  t.stop.target_value =
      node.has("target") ? node.number("target", Range::any()) : -std::numeric_limits<double>::infinity();
  t.stop.max_wall_seconds = node.number("wall_seconds", Range::non_negative());
  t.threads = size_value(node, "threads", 0, 4096);
  const bool early = node.boolean("early_termination");

  const ConfigNode a = node.child("aspso");
  AspsoSettings& as = t.settings.aspso;
  as.swarm_size = size_value(a, "swarm_size", 1, 100000);
  as.theta_hi = a.number("theta_hi", Range::any());
  as.theta_lo = a.number("theta_lo", Range::any());
  as.c_max = size_value(a, "c_max", 0, 100000);
  as.w_min = a.number("w_min", Range::any());
  as.w_max = a.number("w_max", Range::any());
  as.c1_min = a.number("c1_min", Range::any());
  as.c1_max = a.number("c1_max", Range::any());
  as.c2_min = a.number("c2_min", Range::any());
  as.c2_max = a.number("c2_max", Range::any());
  as.mutate_fraction = a.number("mutate_fraction", Range::any());
  as.de_F = a.number("de_F", Range::any());
  as.velocity_clamp = a.number("velocity_clamp", Range::any());
  as.bound_handling = a.string("bound_handling", {"clamp", "reflect"});
  as.early_termination = early;
  validated(as, a);

  const ConfigNode p = node.child("pso");
  PsoSettings& ps = t.settings.pso;
  ps.swarm_size = size_value(p, "swarm_size", 1, 100000);
  ps.w_start = p.number("w_start", Range::any());
  ps.w_end = p.number("w_end", Range::any());
  ps.c1 = p.number("c1", Range::any());
  ps.c2 = p.number("c2", Range::any());
  ps.velocity_clamp = p.number("velocity_clamp", Range::any());
  ps.bound_handling = p.string("bound_handling", {"clamp", "reflect"});
  ps.early_termination = early;
  validated(ps, p);

  const ConfigNode nl = node.child("nlopt");
  NloptSettings& ns = t.settings.nlopt;
  ns.record_every = size_value(nl, "record_every", 1, 100000000);
  ns.population = size_value(nl, "population", 0, 100000000);
  ns.local_maxeval = size_value(nl, "local_maxeval", 0, 100000000);
  ns.local_xtol_rel = nl.number("local_xtol_rel", Range::positive());
  validated(ns, nl);
  validated(t.stop, node);

  t.space = read_parameter_space(node, t.law, n);
  return t;
}

}  // namespace armtune
