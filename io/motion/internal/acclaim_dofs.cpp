#include "io/motion/internal/acclaim_dofs.hpp"

namespace mv::io::internal {

std::vector<int> dof_slots(std::span<const ChannelType> channels) {
  std::vector<int> rotation_slots;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (is_rotation(channels[i])) rotation_slots.push_back(static_cast<int>(i));
  }
  std::vector<int> slots(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) slots[i] = static_cast<int>(i);
  const std::size_t n = rotation_slots.size();
  for (std::size_t k = 0; k < n; ++k) slots[rotation_slots[k]] = rotation_slots[n - 1 - k];
  return slots;
}

std::vector<ChannelType> channels_from_dofs(std::span<const ChannelType> dofs) {
  // Rotation slots depend only on which positions hold rotations, the same in both lists.
  const std::vector<int> slots = dof_slots(dofs);
  std::vector<ChannelType> channels(dofs.size());
  for (std::size_t i = 0; i < dofs.size(); ++i) channels[slots[i]] = dofs[i];
  return channels;
}

}  // namespace mv::io::internal
