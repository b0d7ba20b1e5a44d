#include "progress_log.hpp"

#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace armtune::cli {

namespace {
nlohmann::ordered_json or_null(double v) {
  return v == kNotApplicable ? nlohmann::ordered_json() : nlohmann::ordered_json(v);
}
}  // namespace

std::string progress_json_line(const IterationRecord& r) {
  // an ordered object, so every line lists the fields in the documented order
  nlohmann::ordered_json j;
  j["iteration"] = r.iteration;
  j["evaluations"] = r.evaluations;
  j["best"] = r.best;
  j["mean"] = r.mean;
  j["diversity"] = or_null(r.diversity);
  j["state"] = r.state == "-" ? nlohmann::ordered_json() : nlohmann::ordered_json(r.state);
  j["w"] = or_null(r.w);
  j["c1"] = or_null(r.c1);
  j["c2"] = or_null(r.c2);
  j["mutated"] = r.mutated;
  j["elapsed_s"] = r.wall_seconds;
  return j.dump();
}

ProgressLog::ProgressLog(const std::string& path, bool append) : path_(path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  file_ = std::fopen(path.c_str(), append ? "a" : "w");
  if (!file_) throw std::runtime_error("cannot open " + path + " for writing");
}

ProgressLog::~ProgressLog() {
  if (file_) std::fclose(file_);
}

void ProgressLog::write(const IterationRecord& r) {
  const std::string line = progress_json_line(r) + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0)
    throw std::runtime_error("cannot write " + path_);
}

}  // namespace armtune::cli
