#pragma once
// The robot of the registry's MARM scenarios: the final prototype with co-designed link lengths
// (problems/src/marm/marm_scenarios.cpp says why; docs/marm-codesign.md has the sweep).
#include "marmot/problems/marm/marm_parameters.hpp"

namespace marmot::marm {

constexpr double kCodesignedThigh = 0.55;  ///< m, hip pitch to knee pitch axis
constexpr double kCodesignedShin = 0.60;   ///< m, knee pitch to wrist pitch axis

/// MarmParameters::preset(Final) with the co-designed thigh and shin.
MarmParameters singleStanceParameters();

}  // namespace marmot::marm
