// armtune export-mjcf: an arm (DH table or URDF) as an MJCF model to open in MuJoCo's viewer
// (issue 12; the mapping is documented in plants/exporters/mjcf_writer.hpp).
#include <cstdio>
#include <string>
#include <vector>

#include "armtune/plants/exporters/mjcf_writer.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"

namespace armtune::cli {

namespace {

struct ExportOptions {
  std::string arm;
  std::string out;
  double timestep = 0.0;
  std::string integrator;
  bool bare = false;
  std::vector<std::string> sets;
};

int run_export_mjcf(const ExportOptions& o) {
  const ArmModel model = load_arm(o.arm, o.sets);
  MjcfOptions mj;
  mj.timestep = o.timestep;
  if (o.integrator == "rk4") mj.integrator = MjcfIntegrator::rk4;
  if (o.integrator == "euler") mj.integrator = MjcfIntegrator::euler;
  // For a user: the arm as armtune knows it, with what MuJoCo can express of its joints.
  mj.joint_friction = mj.joint_limits = mj.motors = mj.inertia_boxes = !o.bare;
  write_file_atomic(o.out, arm_to_mjcf(model, mj));
  std::printf("wrote %s: arm %s, %d joints (open it with MuJoCo's simulate viewer)\n", o.out.c_str(),
              model.name.c_str(), model.dof());
  return 0;
}

}  // namespace

void register_export_mjcf(Registry& r) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub =
      r.app->add_subcommand("export-mjcf", "Write an arm as an MJCF model for MuJoCo (its viewer, its simulator)");
  sub->add_option("--arm", o->arm, "Arm description: a DH table (.toml) or a URDF (.urdf)")->required();
  sub->add_option("--out", o->out, "MJCF file to write, e.g. arm.xml")->required();
  sub->add_option("--timestep", o->timestep, "MuJoCo timestep, s (default: MuJoCo's)")->check(CLI::PositiveNumber);
  sub->add_option("--integrator", o->integrator, "MuJoCo integrator (default: MuJoCo's)")
      ->check(CLI::IsMember({"rk4", "euler"}));
  sub->add_flag("--bare", o->bare,
                "Bodies, joints and inertials only: no joint damping/frictionloss, ranges, motors or "
                "inertia-box geoms");
  add_set_option(sub, o->sets);
  r.add(sub, [o] { return run_export_mjcf(*o); });
}

}  // namespace armtune::cli
