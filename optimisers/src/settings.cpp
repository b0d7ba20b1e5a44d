// Every optimiser setting, described once (method.md §7): these tables are the [tuning] reader
// (readers/tuning_reader.cpp), the validate() of each struct and the run record's
// optimizer_settings (cli/tune_outputs.cpp).
#include "armtune/optimisers/settings.hpp"

#include <limits>

#include "armtune/config/fields.hpp"
#include "armtune/optimisers/optimizer.hpp"

namespace armtune {

namespace {

constexpr long kMaxSwarm = 100000;     // particles
constexpr long kMaxCount = 100000000;  // evaluations, iterations, records

// The fields both swarms share; ASPSO needs min_swarm = 4 (DE/rand/1 takes three others).
constexpr EnumName<BoundHandling> kBoundHandling[] = {{BoundHandling::clamp, "clamp"},
                                                      {BoundHandling::reflect, "reflect"}};

FieldTable<SwarmSettings> swarm_fields(long min_swarm, const std::string& name) {
  return FieldTable<SwarmSettings>(
      name, {integer_field("swarm_size", &SwarmSettings::swarm_size, min_swarm, kMaxSwarm, "N, particles"),
             number_field("velocity_clamp", &SwarmSettings::velocity_clamp, Range::open_closed(0.0, 1.0),
                          "|v_d| <= this, normalised units"),
             enum_field("bound_handling", &SwarmSettings::bound_handling, kBoundHandling,
                        "clamp: to the face, velocity zeroed; reflect: mirrored, velocity negated"),
             flag_field("early_termination", &SwarmSettings::early_termination,
                        "pass each particle's pbest cost as its evaluation bound (exact, method.md §6)")
                 .from_parent()});
}

}  // namespace

const char* bound_handling_to_string(BoundHandling handling) { return enum_to_string(kBoundHandling, handling); }

bool string_to_bound_handling(const std::string& text, BoundHandling* handling) {
  return string_to_enum(kBoundHandling, text, handling);
}

std::vector<std::string> bound_handling_names() { return enum_names(kBoundHandling); }

const FieldTable<AspsoSettings>& aspso_fields() {
  static const FieldTable<AspsoSettings> table = [] {
    using A = AspsoSettings;
    const Range unit = Range::closed(0.0, 1.0);
    FieldTable<A> t("aspso",
                    {number_field("theta_hi", &A::theta_hi, Range::open_closed(0.0, 1.0),
                                  "normalised diversity above which the swarm explores"),
                     number_field("theta_lo", &A::theta_lo, Range::open(0.0, 1.0),
                                  "normalised diversity at or below which it converges or stagnates"),
                     integer_field("c_max", &A::c_max, 1, kMaxSwarm, "iterations without improvement = stagnation"),
                     number_field("w_min", &A::w_min, unit, "inertia at d̂ = 0"),
                     number_field("w_max", &A::w_max, unit, "inertia at d̂ = 1"),
                     number_field("c1_min", &A::c1_min, Range::non_negative(), "cognitive coefficient at d̂ = 0"),
                     number_field("c1_max", &A::c1_max, Range::non_negative(), "cognitive coefficient at d̂ = 1"),
                     number_field("c2_min", &A::c2_min, Range::non_negative(), "social coefficient at d̂ = 1"),
                     number_field("c2_max", &A::c2_max, Range::non_negative(), "social coefficient at d̂ = 0"),
                     number_field("mutate_fraction", &A::mutate_fraction, Range::open_closed(0.0, 1.0),
                                  "share of the swarm (worst pbest) a stagnation move mutates"),
                     number_field("de_F", &A::de_F, Range::open_closed(0.0, 2.0), "DE/rand/1 scale factor F")},
                    {{"theta_lo", "theta_hi", true},
                     {"w_min", "w_max", false},
                     {"c1_min", "c1_max", false},
                     {"c2_min", "c2_max", false}});
    t.include(swarm_fields(4, "aspso"));
    return t;
  }();
  return table;
}

const FieldTable<PsoSettings>& pso_fields() {
  static const FieldTable<PsoSettings> table = [] {
    using P = PsoSettings;
    const Range unit = Range::closed(0.0, 1.0);
    FieldTable<P> t("pso", {number_field("w_start", &P::w_start, unit, "inertia at the first move"),
                            number_field("w_end", &P::w_end, unit, "inertia at the last move of the budget"),
                            number_field("c1", &P::c1, Range::non_negative(), "cognitive coefficient"),
                            number_field("c2", &P::c2, Range::non_negative(), "social coefficient")});
    t.include(swarm_fields(1, "pso"));
    return t;
  }();
  return table;
}

const FieldTable<NloptSettings>& nlopt_fields() {
  using N = NloptSettings;
  static const FieldTable<N> table(
      "nlopt",
      {integer_field("record_every", &N::record_every, 1, kMaxCount, "evaluations per convergence record"),
       integer_field("population", &N::population, 0, kMaxCount, "CRS2/ISRES/ESCH population; 0 = NLopt's default"),
       integer_field("local_maxeval", &N::local_maxeval, 0, kMaxCount,
                     "MLSL: evaluations per LN_BOBYQA search; 0 = max(4 (D + 1), budget / 10)"),
       number_field("local_xtol_rel", &N::local_xtol_rel, Range::positive(), "MLSL: relative x tolerance")});
  return table;
}

const FieldTable<StopCriteria>& stop_fields() {
  using S = StopCriteria;
  static const FieldTable<S> table(
      "stop",
      {integer_field("budget", &S::max_evaluations, 1, kMaxCount, "evaluations, counted alike for every optimiser")
           .record_as("max_evaluations"),
       integer_field("iterations", &S::max_iterations, 1, kMaxCount, "iterations after the initial one; absent = off")
           .absent_means(FieldValue(std::uint64_t{std::numeric_limits<std::size_t>::max()}))
           .record_as("max_iterations"),
       integer_field("stall_iterations", &S::stall_iterations, 0, kMaxCount,
                     "stop after this many iterations without a new best; 0 = off"),
       number_field("target", &S::target_value, Range::any(), "stop once the best cost is <= this; absent = off")
           .absent_means(FieldValue(-std::numeric_limits<double>::infinity()))
           .record_as("target_value")
           .unrecorded(),
       number_field("wall_seconds", &S::max_wall_seconds, Range::non_negative(), "s; 0 = off")
           .record_as("max_wall_seconds")});
  return table;
}

void AspsoSettings::validate() const { aspso_fields().validate(*this); }
void PsoSettings::validate() const { pso_fields().validate(*this); }
void NloptSettings::validate() const { nlopt_fields().validate(*this); }
void StopCriteria::validate() const { stop_fields().validate(*this); }

}  // namespace armtune
