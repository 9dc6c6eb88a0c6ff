#pragma once

namespace flatchute {

//! The channel's walls: the base (z = 0) and the side walls at y = 0 (left) and y = W (right).
enum WallId { base_wall = 0, left_wall = 1, right_wall = 2 };
constexpr int wall_count = 3;

}  // namespace flatchute
