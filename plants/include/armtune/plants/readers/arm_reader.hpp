// Loading an arm description (configs/arms/*.toml) with full validation (method.md §1.1).
#pragma once

#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/config/config.hpp"

namespace armtune {

// Reads an arm from a node holding `name`, `gravity`, `[[link]]` (a standard DH table, dh.hpp:
// d, a, alpha, theta_offset, mass, com[3], inertia[6] = Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the
// CoM in frame i), `[limits]` (effort, velocity, optional position_lower/position_upper),
// `[friction]` and optional `armature`. Any number of links >= 1. Throws ConfigError naming
// file, key and what is allowed.
ArmModel read_arm(const ConfigNode& node);

// Reads a [friction] table (coulomb, viscous, smoothing; optional static, stribeck,
// stribeck_velocity) for n joints.
FrictionParams read_friction(const ConfigNode& node, int n);

// Loads and validates a whole arm file, chosen by extension: a DH table (.toml, read_arm; unknown
// keys rejected) or a URDF (.urdf, readers/urdf_reader.hpp). `overrides`: --set values, keys of
// the TOML file or of the URDF's side table.
ArmModel load_arm(const std::string& path, const std::vector<std::string>& overrides = {});

// The arm an experiment config names (its `arm` key, resolved to `path`), by extension: a DH
// table as load_arm(path), or a URDF with the experiment's optional [urdf] side table
// (readers/urdf_reader.hpp; its keys are marked read in the experiment's document). A [urdf]
// table next to a DH arm is refused, naming the key.
ArmModel load_experiment_arm(const std::string& path, const ConfigNode& experiment);

// Checks an inertia tensor (about the CoM): symmetric, positive definite and its principal
// moments satisfying the triangle inequality. Returns an empty string when valid, else why not.
std::string inertia_problem(const Eigen::Matrix3d& inertia);

}  // namespace armtune
