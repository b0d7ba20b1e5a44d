// Loading an arm description (configs/arms/*.toml) with full validation (SPEC §1).
#pragma once

#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/config/config.hpp"

namespace armtune {

// Reads an arm from a node holding `name`, `gravity`, `[[link]]` (d, a, alpha, theta_offset,
// mass, com[3], inertia[6] = Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the CoM in frame i),
// `[limits]` (effort, velocity), `[friction]` and optional `armature`. Any number of links
// >= 1. Throws ConfigError naming file, key and what is allowed.
ArmModel read_arm(const ConfigNode& node);

// Loads and validates a whole arm file (unknown keys rejected). `overrides`: --set values.
ArmModel load_arm(const std::string& path, const std::vector<std::string>& overrides = {});

// Checks an inertia tensor (about the CoM): symmetric, positive definite and its principal
// moments satisfying the triangle inequality. Returns an empty string when valid, else why not.
std::string inertia_problem(const Eigen::Matrix3d& inertia);

}  // namespace armtune
