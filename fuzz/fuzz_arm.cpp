// libFuzzer target: an arm file's text through load_arm (plants/readers/arm_reader.hpp), as a
// DH table (.toml, `base` files included) or, when it starts with '<', as a URDF (.urdf: urdfdom,
// then armtune's URDF reader with the compiled-in side-table defaults). An accepted arm is then
// used as every command uses it — mass matrix, gravity and forward dynamics at q = 0 — so a
// value the validation let through cannot crash the dynamics either. A refusal is a ConfigError;
// forward_dynamics' documented std::runtime_error (M not positive definite) is accepted too.
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "armtune/config/error.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "sandbox.hpp"

namespace {

bool looks_like_xml(const std::string& text) {
  for (char c : text)
    if (!std::isspace(static_cast<unsigned char>(c))) return c == '<';
  return false;
}

void use_arm(const armtune::ArmModel& model) {
  armtune::ArmData data(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.dof());
  armtune::mass_matrix(model, data, zero);
  armtune::gravity(model, data, zero);
  try {
    armtune::forward_dynamics(model, data, zero, zero, zero);
  } catch (const std::runtime_error&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  armtune::fuzz::install_sandbox();
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string path =
      armtune::fuzz::put_input(looks_like_xml(text) ? "arms/fuzz-input.urdf" : "arms/fuzz-input.toml", text);
  try {
    use_arm(armtune::load_arm(path));
  } catch (const armtune::ConfigError&) {
  }
  return 0;
}
