// armtune verify-bounds: Theorem 1 and Corollary 1 of method.md §2.1 checked numerically (§8.1,
// "Bound checks", issue 6) — at one (α, δ), over a table of α and δ, or along the error
// signals of a recorded run.
//
// Exit codes: 0 every Theorem 1 check holds; 1 a check fails (single check, any table row, any
// joint of a run); 3 the Corollary 1 interval is empty (only when every check holds: a failed
// check is reported first); 2 bad input (α ∉ (0,1), δ ≤ 0, ε̄ or L̄ ≤ 0 or only one of them,
// unreadable files …), nothing written.
//
// C¹: φ_δ was once thought C¹ (method.md §9.3), but φ_δ' jumps at |x| = δ from (1+α)δ^{α−1} to αδ^{α−1}. The
// analysis reports that measured property (c1 = false) separately from the checks; it never
// affects the exit code.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/analysis/bounds.hpp"
#include "armtune/config/config.hpp"
#include "armtune/config/format.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "output_folder.hpp"
#include "study_common.hpp"

namespace armtune::cli {

namespace {

constexpr int kExitCheckFailed = 1;
constexpr int kExitInfeasible = 3;

struct VerifyOptions {
  double alpha = 0.0, delta = 0.0, eps_max = 0.0, lip_max = 0.0;
  CLI::Option *alpha_opt = nullptr, *delta_opt = nullptr, *eps_opt = nullptr, *lip_opt = nullptr;
  bool json = false;
  bool table = false;
  bool force = false;
  std::string alphas, deltas, config, out;
  std::string run;
  int window = 8;
};

const char* kC1Note =
    "docs/method.md §2.1: phi_delta is not C1 at |x| = delta: the slope jumps from (1+alpha) "
    "delta^(alpha-1) inside to alpha delta^(alpha-1) outside (a jump of delta^(alpha-1)). It is C1 "
    "at 0 and everywhere else. Reported as measured; not part of Theorem 1's checks or the exit code.";

std::string g(double v, int digits = 10) { return format_g(v, digits); }

// Both of --eps-max and --lip-max, or neither.
bool want_interval(const VerifyOptions& o) {
  const bool e = o.eps_opt->count() > 0, l = o.lip_opt->count() > 0;
  if (e != l) throw std::invalid_argument("--eps-max and --lip-max go together (Corollary 1 needs both)");
  return e;
}

nlohmann::json interval_json(const DeltaInterval& iv, double eps_max, double lip_max, double delta) {
  nlohmann::json j;
  j["eps_max"] = eps_max;
  j["lip_max"] = lip_max;
  j["interval"] = {iv.lo, iv.hi};
  j["feasible"] = iv.feasible;
  j["delta_in_interval"] = delta_in_interval(iv, delta);
  return j;
}

std::string interval_text(const DeltaInterval& iv, double alpha, double eps_max, double lip_max, double delta) {
  std::ostringstream os;
  os << "Corollary 1 (alpha = " << g(alpha) << ", eps_max = " << g(eps_max) << ", lip_max = " << g(lip_max)
     << "):\n  delta in [((1+alpha)/lip_max)^(1/(1-alpha)), (eps_max (1+alpha)^(1+alpha)/alpha^alpha)^(1/alpha)]"
     << "\n        = [" << g(iv.lo) << ", " << g(iv.hi) << "]  "
     << (iv.feasible ? "non-empty" : "EMPTY: no delta meets both (infeasible design)") << "\n";
  if (iv.feasible)
    os << "  delta = " << g(delta) << (delta_in_interval(iv, delta) ? " lies in it" : " does NOT lie in it")
       << " (L = " << g(lipschitz_bound(alpha, delta), 6) << " vs " << g(lip_max, 6)
       << ", E = " << g(error_bound(alpha, delta), 6) << " vs " << g(eps_max, 6) << ")\n";
  return os.str();
}

// ---- one (alpha, delta) ---------------------------------------------------------------------

int run_single(const VerifyOptions& o) {
  if (o.alpha_opt->count() == 0 || o.delta_opt->count() == 0)
    throw std::invalid_argument("verify-bounds needs --alpha and --delta (or --table, or --run DIR)");
  const bool with_interval = want_interval(o);
  const BoundCheck c = check_bounds(o.alpha, o.delta);  // validates alpha, delta
  DeltaInterval iv;
  if (with_interval) iv = corollary_interval(o.alpha, o.eps_max, o.lip_max);  // validates eps, lip

  const bool holds = c.theorem_holds();
  const int code = !holds ? kExitCheckFailed : (with_interval && !iv.feasible ? kExitInfeasible : 0);
  // Theorem 1's checks only; c1 and c1_at_zero are measured properties (see kC1Note).
  nlohmann::json checks = nlohmann::json::object();
  for (const auto& [name, ok] : c.checks)
    if (name != "c1" && name != "c1_at_zero") checks[name] = ok;

  if (o.json) {
    nlohmann::json j;
    j["alpha"] = c.alpha;
    j["delta"] = c.delta;
    j["lipschitz_bound"] = c.lipschitz_bound;
    j["error_bound"] = c.error_bound;
    j["lipschitz_observed"] = c.lipschitz_numeric;
    j["lipschitz_observed_at"] = c.lipschitz_x;
    j["error_observed"] = c.error_numeric;
    j["error_observed_at"] = c.error_x;
    j["largest_random_quotient"] = c.largest_random_quotient;
    j["continuity_gap"] = c.continuity_gap;
    j["checks"] = checks;
    j["theorem_holds"] = holds;
    j["measured_properties"] = {{"c1", c.checks.at("c1")},
                                {"c1_at_zero", c.checks.at("c1_at_zero")},
                                {"derivative_jump_at_delta", c.derivative_jump},
                                {"derivative_jump_closed_form", std::pow(c.delta, c.alpha - 1.0)},
                                {"derivative_jump_at_zero", c.derivative_jump_at_zero},
                                {"note", kC1Note}};
    if (with_interval) j.update(interval_json(iv, o.eps_max, o.lip_max, o.delta));
    j["exit_code"] = code;
    std::cout << j.dump(2) << "\n";
    return code;
  }

  std::printf("Theorem 1 at alpha = %s, delta = %s\n", g(c.alpha).c_str(), g(c.delta).c_str());
  std::printf("  %-48s %-20s %-20s %s\n", "bound (closed form)", "value", "observed", "1 - observed/bound");
  std::printf("  %-48s %-20.15g %-20.15g %.3e  (pair near x = %.6g)\n", "L = (1+alpha) delta^(alpha-1)",
              c.lipschitz_bound, c.lipschitz_numeric, 1.0 - c.lipschitz_numeric / c.lipschitz_bound, c.lipschitz_x);
  std::printf("  %-48s %-20.15g %-20.15g %.3e  (at x = %.6g; closed form +-%.6g)\n",
              "E = alpha^alpha/(1+alpha)^(1+alpha) delta^alpha", c.error_bound, c.error_numeric,
              1.0 - c.error_numeric / c.error_bound, c.error_x, c.delta * c.alpha / (1.0 + c.alpha));
  std::printf("  largest quotient over random pairs: %.15g (must not exceed L)\n", c.largest_random_quotient);
  std::printf("checks (Theorem 1; the observed suprema must not exceed and must come within 1e-9 of each bound):\n");
  for (auto it = checks.begin(); it != checks.end(); ++it)
    std::printf("  %-24s %s\n", it.key().c_str(), it.value().get<bool>() ? "holds" : "FAILS");
  std::printf("measured, not part of the checks or the exit code:\n");
  std::printf("  %-24s %s (slope jump at |x| = delta: %.6g, closed form delta^(alpha-1) = %.6g)\n", "c1",
              c.checks.at("c1") ? "yes" : "no", c.derivative_jump, std::pow(c.delta, c.alpha - 1.0));
  std::printf("  %-24s %s\n", "c1_at_zero", c.checks.at("c1_at_zero") ? "yes" : "no");
  std::printf("  note: %s\n", kC1Note);
  if (with_interval) std::printf("%s", interval_text(iv, o.alpha, o.eps_max, o.lip_max, o.delta).c_str());
  std::printf("verdict: Theorem 1 %s%s -> exit %d\n", holds ? "holds" : "FAILS",
              with_interval && !iv.feasible ? ", Corollary 1 interval empty" : "", code);
  return code;
}

// ---- the table -------------------------------------------------------------------------------

std::vector<double> parse_list(const std::string& text, const std::string& what) {
  const Eigen::VectorXd v = parse_vector(text, what);  // ConfigError on a bad number
  if (v.size() == 0) throw std::invalid_argument(what + ": empty list");
  return std::vector<double>(v.data(), v.data() + v.size());
}

int run_table(const VerifyOptions& o) {
  if (o.alpha_opt->count() > 0 || o.delta_opt->count() > 0)
    throw std::invalid_argument(
        "--table sweeps --alphas/--deltas (or the config's [bounds]); --alpha/--delta are for one check");
  std::vector<double> alphas, deltas;
  if (!o.config.empty()) {
    auto doc = ConfigDoc::load(o.config);
    ConfigNode b = doc->root().child("bounds");
    alphas = b.list("alphas", Range::open(0.0, 1.0), 1);
    deltas = b.list("deltas", Range::positive(), 1);
    doc->check_unknown();
  }
  if (!o.alphas.empty()) alphas = parse_list(o.alphas, "--alphas");
  if (!o.deltas.empty()) deltas = parse_list(o.deltas, "--deltas");
  if (alphas.empty() || deltas.empty())
    throw std::invalid_argument(
        "--table needs --alphas and --deltas, or --config with a [bounds] table "
        "(e.g. configs/bounds.toml)");
  std::optional<OutputFolder> folder;
  if (!o.out.empty())
    folder.emplace(OutputFolder::open(o.out,
                                      {"verify-bounds", settings_fingerprint({{"alphas", alphas}, {"deltas", deltas}})},
                                      FolderAccess::exclusive, o.force));
  const std::vector<BoundTableRow> rows = bound_table(alphas, deltas);  // validates every value
  bool all = true;
  for (const auto& r : rows) all = all && r.theorem_holds;
  const std::string md = bound_table_markdown(rows);
  if (!o.out.empty()) {
    folder->unit().stage("bounds_table.csv", bound_table_csv(rows));
    folder->unit().stage("bounds_table.md", md);
    folder->unit().commit({}, "bounds_table.md");
  }
  const int code = all ? 0 : kExitCheckFailed;
  if (o.json) {
    nlohmann::json j;
    j["rows"] = nlohmann::json::array();
    for (const auto& r : rows)
      j["rows"].push_back({{"alpha", r.alpha},
                           {"delta", r.delta},
                           {"lipschitz_bound", r.lipschitz_bound},
                           {"lipschitz_observed", r.lipschitz_numeric},
                           {"error_bound", r.error_bound},
                           {"error_observed", r.error_numeric},
                           {"theorem_holds", r.theorem_holds}});
    j["all_hold"] = all;
    if (!o.out.empty()) j["files"] = {o.out + "/bounds_table.csv", o.out + "/bounds_table.md"};
    j["exit_code"] = code;
    std::cout << j.dump(2) << "\n";
    return code;
  }
  std::printf("Theorem 1 over %zu alpha x %zu delta (1 - observed/bound must lie in [0, 1e-9]):\n\n%s\n", alphas.size(),
              deltas.size(), md.c_str());
  if (!o.out.empty()) std::printf("wrote %s/bounds_table.csv and %s/bounds_table.md\n", o.out.c_str(), o.out.c_str());
  std::printf("verdict: %s -> exit %d\n", all ? "Theorem 1 holds at every point" : "some point FAILS", code);
  return code;
}

// ---- along a recorded run ----------------------------------------------------------------------

// The e1..eN columns of timeseries.csv, by header name.
std::vector<std::vector<double>> read_errors(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open (is this a run directory of `armtune simulate`?)");
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(path + ": empty");
  std::vector<int> cols;  // column index of e_j, j = 1..N in order
  {
    std::stringstream ss(line);
    std::string name;
    std::vector<std::pair<int, int>> found;  // (j, column)
    for (int c = 0; std::getline(ss, name, ','); ++c) {
      while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
      if (name.size() >= 2 && name[0] == 'e' && name.find_first_not_of("0123456789", 1) == std::string::npos)
        found.emplace_back(std::atoi(name.c_str() + 1), c);
    }
    for (int j = 1; j <= static_cast<int>(found.size()); ++j) {
      bool ok = false;
      for (const auto& [jj, c] : found)
        if (jj == j) cols.push_back(c), ok = true;
      if (!ok) throw ConfigError(path + ": error columns are not e1..eN (e" + std::to_string(j) + " missing)");
    }
    if (cols.empty()) throw ConfigError(path + ": no e1..eN columns in the header");
  }
  std::vector<std::vector<double>> e(cols.size());
  std::vector<double> row;
  for (long ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    row.clear();
    const char* p = line.c_str();
    while (true) {
      char* end = nullptr;
      row.push_back(std::strtod(p, &end));
      if (end == p) throw ConfigError(path + ":" + std::to_string(ln) + ": not a number");
      p = end;
      if (*p != ',') break;
      ++p;
    }
    for (std::size_t j = 0; j < cols.size(); ++j) {
      if (static_cast<std::size_t>(cols[j]) >= row.size())
        throw ConfigError(path + ":" + std::to_string(ln) + ": too few columns");
      e[j].push_back(row[static_cast<std::size_t>(cols[j])]);
    }
  }
  return e;
}

// alpha or delta of the recorded law (config.controllers.<controller>, else rbf-iitsmc).
double recorded(const nlohmann::json& rec, const std::string& key, const std::string& path) {
  if (rec.contains("config") && rec["config"].contains("controllers")) {
    const auto& ctl = rec["config"]["controllers"];
    for (const std::string& law : {rec.value("controller", std::string("rbf-iitsmc")), std::string("rbf-iitsmc")})
      if (ctl.contains(law) && ctl[law].contains(key) && ctl[law][key].is_number()) return ctl[law][key].get<double>();
  }
  throw ConfigError(path + ": no config.controllers.<law>." + key + " in the record; give --" + key);
}

int run_signal(const VerifyOptions& o) {
  const std::string rec_path = o.run + "/record.json";
  nlohmann::json rec;
  if (o.alpha_opt->count() == 0 || o.delta_opt->count() == 0) {
    std::ifstream in(rec_path);
    if (!in) throw ConfigError(rec_path + ": cannot open (give --alpha and --delta to do without it)");
    try {
      in >> rec;
    } catch (const nlohmann::json::exception& ex) {
      throw ConfigError(rec_path + ": " + ex.what());
    }
  }
  const double alpha = o.alpha_opt->count() ? o.alpha : recorded(rec, "alpha", rec_path);
  const double delta = o.delta_opt->count() ? o.delta : recorded(rec, "delta", rec_path);
  const bool with_interval = want_interval(o);
  // Validate before reading the (large) series.
  const double L = lipschitz_bound(alpha, delta), E = error_bound(alpha, delta);
  DeltaInterval iv;
  if (with_interval) iv = corollary_interval(alpha, o.eps_max, o.lip_max);
  if (o.window < 1) throw std::invalid_argument("--window must be >= 1");
  const auto e = read_errors(o.run + "/timeseries.csv");
  SignalBoundCheckSettings ss;
  ss.window = o.window;
  std::vector<SignalBoundCheck> res;
  bool all = true;
  for (const auto& ej : e) {
    res.push_back(check_signal(alpha, delta, ej, ss));
    all = all && res.back().error_within && res.back().lipschitz_within;
  }
  const int code = !all ? kExitCheckFailed : (with_interval && !iv.feasible ? kExitInfeasible : 0);
  if (o.json) {
    nlohmann::json j;
    j["run"] = o.run;
    j["alpha"] = alpha;
    j["delta"] = delta;
    j["lipschitz_bound"] = L;
    j["error_bound"] = E;
    j["window"] = o.window;
    j["joints"] = nlohmann::json::array();
    for (std::size_t i = 0; i < res.size(); ++i) {
      const auto& r = res[i];
      double max_abs_e = 0.0;
      for (double v : e[i]) max_abs_e = std::max(max_abs_e, std::fabs(v));
      j["joints"].push_back({{"joint", i + 1},
                             {"samples", r.n},
                             {"max_abs_e", max_abs_e},
                             {"error_observed", r.max_error},
                             {"error_observed_index", r.max_error_index},
                             {"lipschitz_observed", r.max_quotient_window},
                             {"lipschitz_observed_consecutive", r.max_quotient_consecutive},
                             {"pairs", r.pairs},
                             {"checks", {{"error_within", r.error_within}, {"lipschitz_within", r.lipschitz_within}}}});
    }
    j["all_within"] = all;
    if (with_interval) j.update(interval_json(iv, o.eps_max, o.lip_max, delta));
    j["exit_code"] = code;
    std::cout << j.dump(2) << "\n";
    return code;
  }
  std::printf(
      "Theorem 1 along the recorded errors of %s (alpha = %s, delta = %s; %zu samples per joint, "
      "pairs up to %d samples apart)\n",
      o.run.c_str(), g(alpha).c_str(), g(delta).c_str(), e.front().size(), o.window);
  std::printf("  E = %.10g, L = %.10g\n", E, L);
  std::printf("%-6s %12s %14s %10s %14s %10s %s\n", "joint", "max|e|", "max|phi-psi|", "/E", "max quotient", "/L",
              "verdict");
  for (std::size_t i = 0; i < res.size(); ++i) {
    const auto& r = res[i];
    double max_abs_e = 0.0;
    for (double v : e[i]) max_abs_e = std::max(max_abs_e, std::fabs(v));
    std::printf("%-6zu %12.4e %14.6e %10.6f %14.6e %10.6f %s\n", i + 1, max_abs_e, r.max_error, r.max_error / E,
                r.max_quotient_window, r.max_quotient_window / L,
                r.error_within && r.lipschitz_within ? "within" : "EXCEEDS");
  }
  std::printf(
      "(/E, /L: observed over bound, never above 1; /E nears 1 when the signal passes |e| = "
      "delta alpha/(1+alpha), /L when two close samples lie just inside |e| = delta)\n");
  if (with_interval) std::printf("%s", interval_text(iv, alpha, o.eps_max, o.lip_max, delta).c_str());
  std::printf("verdict: %s -> exit %d\n", all ? "every joint within both bounds" : "a bound is EXCEEDED", code);
  return code;
}

int run_verify_bounds(const VerifyOptions& o) {
  if (o.table) return run_table(o);
  if (!o.run.empty()) return run_signal(o);
  return run_single(o);
}

}  // namespace

void register_verify_bounds(Registry& r) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "verify-bounds",
      "Check Theorem 1 (Lipschitz and error bounds of phi_delta) and Corollary 1 (the delta interval) numerically");
  o->alpha_opt = add_number_flag(sub, "--alpha", o->alpha, Range::open(0.0, 1.0), "Terminal exponent alpha, in (0, 1)");
  o->delta_opt =
      add_number_flag(sub, "--delta", o->delta, Range::positive(), "Boundary-layer width delta, > 0 (unit of e)");
  o->eps_opt = add_number_flag(sub, "--eps-max", o->eps_max, Range::positive(),
                               "Corollary 1: required maximum approximation error, > 0");
  o->lip_opt = add_number_flag(sub, "--lip-max", o->lip_max, Range::positive(),
                               "Corollary 1: required maximum Lipschitz constant, > 0");
  sub->add_flag("--json", o->json, "Print one JSON object instead of text");
  auto* table = sub->add_flag("--table", o->table, "Sweep alpha x delta grids and print/write the table");
  add_numbers_flag(sub, "--alphas", o->alphas, Range::open(0.0, 1.0),
                   "--table: comma-separated alphas, e.g. 0.2,0.5,0.8")
      ->needs(table);
  add_numbers_flag(sub, "--deltas", o->deltas, Range::positive(),
                   "--table: comma-separated deltas, e.g. 1e-3,1e-2,1e-1")
      ->needs(table);
  sub->add_option("--config", o->config,
                  "--table: a TOML with a [bounds] table (alphas, deltas), e.g. configs/bounds.toml")
      ->needs(table);
  sub->add_option("--out", o->out, "--table: write <DIR>/bounds_table.csv and <DIR>/bounds_table.md")->needs(table);
  add_force_option(sub, o->force);
  auto* run =
      sub->add_option("--run", o->run,
                      "Check the bounds along e1..eN of <DIR>/timeseries.csv (alpha, delta from <DIR>/record.json "
                      "unless given)");
  add_integer_flag(sub, "--window", o->window, 1, 1000000,
                   "--run: difference quotients of samples up to this far apart (default 8)")
      ->needs(run);
  table->excludes(run);
  r.add(sub, [o] { return run_verify_bounds(*o); });
}

}  // namespace armtune::cli
