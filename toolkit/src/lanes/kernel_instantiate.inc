// The body of kernel_<target>.cpp: the closed-loop kernels for ARMTUNE_LANES_TAG and their table.
#include "loop_impl.hpp"
#include "loop_tables.hpp"

namespace armtune::lanes {

using Tag = ARMTUNE_LANES_TAG;

template void lane_setup<Tag>(const LoopView&, const GroupView&, int);
template void lane_restart<Tag>(const LoopView&, const GroupView&, int);
template int lane_run<Tag>(const LoopView&, const GroupView&, long);

extern const LoopKernels ARMTUNE_LANES_LOOP_TABLE = {static_cast<int>(Vec<Tag>::size), &lane_setup<Tag>,
                                                     &lane_restart<Tag>, &lane_run<Tag>};

}  // namespace armtune::lanes
