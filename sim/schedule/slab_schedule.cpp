#include "schedule/slab_schedule.hpp"

#include <cmath>

namespace flatchute {

void SlabSchedule::bin(const Grains& g, const std::vector<double>& y, double skin, const Channel& box) {
  const std::size_t n = g.size();
  if (slab_of_.size() != n) {  // the grains (and so their largest diameter) are those of the run: once
    double d_max = 0;
    for (double d : g.diameter) d_max = std::max(d_max, d);
    slabs_ = std::max(1, static_cast<int>(box.width / (d_max + skin)));
    if (box.periodic_y && slabs_ % 2 == 1) slabs_ = slabs_ > 1 ? slabs_ - 1 : 1;  // the colours must alternate around
    periodic_ = box.periodic_y && slabs_ > 1;
    slab_of_.resize(n);
    slab_grains_.resize(n);
    even_done_ = std::vector<EvenSlabDone>(slabs_of_colour(0));
  }
  const double width = box.width / slabs_;
  slab_start_.assign(static_cast<std::size_t>(slabs_) + 1, 0);
  mobile_before_.assign(static_cast<std::size_t>(slabs_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    slab_of_[i] = static_cast<std::uint32_t>(std::clamp(static_cast<int>(std::floor(y[i] / width)), 0, slabs_ - 1));
    ++slab_start_[slab_of_[i] + 1];
    mobile_before_[slab_of_[i] + 1] += i < g.mobile_count;
  }
  for (int s = 0; s < slabs_; ++s) slab_start_[s + 1] += slab_start_[s], mobile_before_[s + 1] += mobile_before_[s];
  slab_fill_.assign(slab_start_.begin(), slab_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) slab_grains_[slab_fill_[slab_of_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace flatchute
