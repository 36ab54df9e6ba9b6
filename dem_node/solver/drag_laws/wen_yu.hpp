#pragma once
// The Wen-Yu coefficient (see wen_yu.cpp), shared with Gidaspow's law, which uses it above
// eps = 0.8.
#include "dem_node/solver/drag_law.hpp"

namespace coflux::dem {

double wen_yu_coefficient(const DragInput& in);

}  // namespace coflux::dem
