#pragma once
#include <cstdint>

#include <Random123/philox.h>

namespace flatchute {

//! What a random number is for; part of the generator's key, so that streams never overlap.
enum class RandomPurpose : std::uint64_t { diameter = 1, position = 2, velocity = 3, base_grain = 4 };

//! \brief Counter-based randomness (Philox4x64): a draw is addressed by (seed, purpose, grain, index),
//! so it does not depend on thread count, loop order or how many draws were made before.
//! Returns four uniform numbers in [0, 1) with 53 random bits each.
inline void uniform4(std::uint64_t seed, RandomPurpose purpose, std::uint64_t grain, std::uint64_t index,
                     double out[4]) {
  r123::Philox4x64 rng;
  r123::Philox4x64::ctr_type ctr = {{grain, index, 0, 0}};
  r123::Philox4x64::key_type key = {{seed, static_cast<std::uint64_t>(purpose)}};
  auto r = rng(ctr, key);
  for (int k = 0; k < 4; ++k) out[k] = static_cast<double>(r.v[k] >> 11) * 0x1.0p-53;
}

}  // namespace flatchute
