#pragma once
// The one convention that maps an Acclaim dof list onto joint channels, shared by the ASF
// reader (which builds the channels) and the AMC reader (which places values in them).
//
// ASF/AMC composes the dof rotations so that the first listed is applied first:
// dof `rx ry rz` gives M = Rz * Ry * Rx. Joint channels compose left to right (BVH), so
// the rotations are written in reverse order, each rotation slot of the list taking the
// rotation from the mirrored slot. Translations keep their slots (they only add).
// Example: `TX TY TZ RX RY RZ` -> Xposition Yposition Zposition Zrotation Yrotation Xrotation.

#include <span>
#include <vector>

#include "engine/skeleton/skeleton.hpp"

namespace mv::io::internal {

/// Joint channels for a dof list in file order.
std::vector<ChannelType> channels_from_dofs(std::span<const ChannelType> dofs);

/// For each value position of an AMC line (file dof order), the index into
/// `channels` (as built by channels_from_dofs) that receives it. The mapping is its own
/// inverse, so it also recovers the file order from the channels.
std::vector<int> dof_slots(std::span<const ChannelType> channels);

}  // namespace mv::io::internal
