// Run records and outputs: JSON records (config, seed, versions, results), CSV time series,
// all written atomically (a temporary file renamed into place, so a reader never sees half a
// file and a failed run leaves nothing behind).
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"

namespace armtune {

// Writes `content` to `path` via a temporary file in the same directory and rename(2).
// Creates missing parent directories. Throws std::runtime_error on failure.
void write_file_atomic(const std::string& path, const std::string& content);

// armtune version, git revision, compiler, Eigen, ODE, toml++, nlohmann-json versions.
nlohmann::json versions_json();

// Per-joint metrics, cost terms, status/reason and stop time of a run.
nlohmann::json result_json(const RunResult& r);

// The common head of every record: command, config path, config (as loaded, after overrides),
// seed, versions, start time (UTC ISO 8601).
nlohmann::json record_head(const std::string& command, const Experiment& x);

// timeseries.csv: t, q1..qN, dq1..dqN, qref1..qrefN, e1..eN, tau1..tauN[, s1..sN] (%.6f for t,
// %.9g for the rest): the header line, then rows [from, to) appended to `out`.
std::string timeseries_csv(const Trace& trace);
std::string timeseries_csv_header(const Trace& trace);
void append_timeseries_rows(const Trace& trace, Eigen::Index from, Eigen::Index to, std::string& out);

// Vector / matrix to JSON arrays.
nlohmann::json to_json_vector(const Eigen::VectorXd& v);

}  // namespace armtune
