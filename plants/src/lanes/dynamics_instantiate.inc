// The body of dynamics_<target>.cpp: explicit instantiations of every lane-dynamics and plant
// kernel for ARMTUNE_LANES_TAG, and that target's kernel tables (target_tables.hpp).
#include "plant_impl.hpp"
#include "target_tables.hpp"

namespace armtune::lanes {

using Tag = ARMTUNE_LANES_TAG;

template void lane_forward_kinematics<Tag>(const LaneArmView&, const DynamicsView&, const double*);
template void lane_inverse_dynamics<Tag>(const LaneArmView&, const DynamicsView&, const double*, const double*,
                                         const double*);
template void lane_inverse_dynamics_two_rate<Tag>(const LaneArmView&, const DynamicsView&, const double*, const double*,
                                                  const double*, const double*);
template void lane_inverse_dynamics_two_rate_at_kinematics<Tag>(const LaneArmView&, const DynamicsView&, const double*,
                                                                const double*, const double*);
template void lane_mass_matrix<Tag>(const LaneArmView&, const DynamicsView&, const double*);
template void lane_forward_dynamics<Tag>(const LaneArmView&, const DynamicsView&, const double*, const double*,
                                         const double*);
template void lane_plant_advance<Tag>(const LanePlantView&, const LanePlantWorkView&, double*, double*, const double*,
                                      const double*);
template void lane_plant_advance_at_kinematics<Tag>(const LanePlantView&, const LanePlantWorkView&, double*, double*,
                                                    const double*, const double*);
template void lane_forward_kinematics_twin<Tag>(const LaneArmView&, const DynamicsView&, const LaneArmView&,
                                                const DynamicsView&, const double*);
template void lane_inverse_dynamics_at_kinematics<Tag>(const LaneArmView&, const DynamicsView&, const double*,
                                                       const double*);
template void lane_external_torque<Tag>(const LanePlantView&, const double*, const double*, double*, double*);

extern const DynamicsKernels ARMTUNE_LANES_DYNAMICS_TABLE = {
    static_cast<int>(Vec<Tag>::size),     &lane_forward_kinematics<Tag>, &lane_inverse_dynamics<Tag>,
    &lane_inverse_dynamics_two_rate<Tag>, &lane_mass_matrix<Tag>,        &lane_forward_dynamics<Tag>};
extern const PlantKernels ARMTUNE_LANES_PLANT_TABLE = {static_cast<int>(Vec<Tag>::size), &lane_plant_advance<Tag>,
                                                       &lane_external_torque<Tag>};

}  // namespace armtune::lanes
