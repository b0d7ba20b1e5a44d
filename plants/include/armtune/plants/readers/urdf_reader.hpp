// Reading an arm from a URDF through urdfdom (method.md §1.1), plus the side table of what
// armtune needs and a URDF does not say (configs/arms/urdf-defaults.toml, docs/configuration.md).
//
// What is read: the serial chain of revolute/continuous joints from the root link (or
// side-table root_link) down to one tip; each joint's origin (xyz/rpy) as its placement in the
// parent moving link's frame (fixed joints in between composed in), its axis, <limit> (effort,
// velocity, lower/upper; a continuous joint has no position limits) and <dynamics> (damping →
// viscous friction, friction → Coulomb friction). Fixed joints fold their child links into the
// moving link they hang from: masses add, the CoM is the mass-weighted mean and the inertias
// about it combine by the parallel-axis theorem, all in that link's frame; links rigidly attached
// to the root are the fixed base and their inertials are not used. <visual> and <collision> are
// ignored. Each link's <inertial> (origin xyz/rpy, mass, inertia) becomes its mass properties in
// its link frame (inertial frame = identity).
//
// Refused, with one line naming the file and the element (ConfigError, exit 2): an unreadable or
// ill-formed file (urdfdom's message), a branching chain (two moving joints below one rigid
// body), prismatic/floating/planar joints, mimic joints, a moving link without <inertial>, a
// non-positive mass or a non-physical inertia (inertia_problem), a zero axis, a joint without
// effort/velocity limits that the side table does not give either, a side-table key out of
// range, a root_link/tip_link that does not exist or is not where it must be.
#pragma once

#include <optional>
#include <string>

#include "armtune/plants/arm_model.hpp"
#include "armtune/config/config.hpp"

namespace armtune {

// True when `path` names a URDF (ends in .urdf, any case).
bool is_urdf_path(const std::string& path);

// The side table's defaults: the text of configs/arms/urdf-defaults.toml, compiled in.
const char* urdf_side_table_defaults();

// The arm of the URDF file `path`. side_table: the experiment config's [urdf] table (or the
// root of a --set document), std::nullopt for the defaults only. Keys of side_table are marked
// read, so the caller's check_unknown() catches misspelt ones.
ArmModel load_urdf_arm(const std::string& path, const std::optional<ConfigNode>& side_table);

// The same from URDF text in memory; `file` names it in messages.
ArmModel parse_urdf_arm(const std::string& xml, const std::string& file, const std::optional<ConfigNode>& side_table);

}  // namespace armtune
