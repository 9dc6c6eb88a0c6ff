// A second contact law plugs in without touching the neighbour list or the checkpoint's code: a
// rolling resistance with its own history record, carried by ContactList through a reordering (on 1
// and 3 threads) and through the checkpoint's history datasets (docs/model.md, "Adding a contact model").
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "helpers.hpp"
#include "io/contact_histories.hpp"
#include "neighbor/verlet_list.hpp"

using namespace flatchute;

namespace {

//! The history of a spring-type rolling resistance beside the paper's tangential spring: the rolling
//! displacement s_r = ∫ R_eff (ω_i − ω_j) × n dt does not change sign when the bodies are swapped
//! (n and ω_i − ω_j both do), the tangential spring does.
struct RollingHistory {
  Vec3 spring = Vec3::Zero();   //!< tangential spring (D)
  Vec3 rolling = Vec3::Zero();  //!< rolling spring (D)

  static constexpr std::array<HistoryField, 2> fields{{{"spring", "D", 3}, {"rolling", "D", 3}}};
  static constexpr int values = 6;
  RollingHistory swapped() const { return {Vec3(-spring), rolling}; }
  bool empty() const { return spring == Vec3::Zero() && rolling == Vec3::Zero(); }
  void write_values(double* out) const {
    for (int a = 0; a < 3; ++a) out[a] = spring[a], out[3 + a] = rolling[a];
  }
  static RollingHistory from_values(const double* in) {
    return {Vec3(in[0], in[1], in[2]), Vec3(in[3], in[4], in[5])};
  }
};

//! The rolling resistance itself, a pure function of one contact: the rolling spring grows by the
//! step's rolling displacement (in the tangent plane), the torque per unit R_eff is −k_r s_r capped at
//! μ_r |F_n|, and a spring past the cap is set back onto it. Returns the torque per unit R_eff (mg).
Vec3 rolling_resistance(double k_r, double mu_r, double normal_force, const Vec3& n, const Vec3& step_rolling,
                        RollingHistory& h) {
  h.rolling += step_rolling - step_rolling.dot(n) * n;
  const Vec3 trial = -k_r * h.rolling;
  const double limit = mu_r * std::abs(normal_force);
  if (trial.norm() <= limit) return trial;
  const Vec3 capped = (limit / trial.norm()) * trial;
  h.rolling = -capped / k_r;
  return capped;
}

}  // namespace

TEST_CASE("a rolling resistance's spring is capped at mu_r |F_n| and keeps to the tangent plane", "[history]") {
  RollingHistory h;
  const Vec3 n(0, 0, 1);
  // Below the cap: the torque is the spring's, −k_r s_r, and the normal part of the step is dropped.
  Vec3 torque = rolling_resistance(100.0, 0.1, 10.0, n, Vec3(0.001, 0.0, 0.5), h);
  CHECK(h.rolling.isApprox(Vec3(0.001, 0, 0)));
  CHECK(torque.isApprox(Vec3(-0.1, 0, 0)));
  // Past it: |torque| = μ_r |F_n|, and the spring is set back to the cap.
  torque = rolling_resistance(100.0, 0.1, 10.0, n, Vec3(0.05, 0.0, 0.0), h);
  CHECK(torque.norm() == Approx(1.0));
  CHECK(h.rolling.norm() == Approx(0.01));
  CHECK(h.swapped().rolling == h.rolling);
  CHECK(h.swapped().spring == Vec3(-h.spring));
}

TEST_CASE("a second law's history follows the grains through a reordering, on any number of threads",
          "[history]") {
  const Channel box{6.0, 6.0, true};
  const Grains g = test::random_grains(300, box, 3.0, 21);
  ContactList<RollingHistory> before;
  before.build(g, box, 0.3);
  for (std::uint32_t i = 0; i < before.row_count(); ++i)
    for (auto k = before.row_start[i]; k < before.row_start[i + 1]; ++k) {
      if (k % 5 == 0) continue;  // no history to carry
      before.history[k] = {Vec3(i + 0.001 * before.partner[k], -1.0 - i, 0.5 * k), Vec3(k, 2.0 * i, -3.0)};
      before.touching[k] = static_cast<std::uint8_t>(k % 2);
    }
  std::vector<std::uint32_t> order(g.size());  // new index i holds old grain order[i] (7919 is prime to 300)
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = (i * 7919u) % 300u;
  Grains reordered = g;
  reordered.permute(order);
  for (int threads : {1, 3}) {
    ContactList<RollingHistory> after = before;
    test::rebuild_on_threads(after, reordered, box, &order, threads);
    INFO(threads << " threads");
    REQUIRE(after.pair_count() == before.pair_count());
    std::size_t carried = 0, mismatched = 0;
    for (std::uint32_t i = 0; i < after.row_count(); ++i)
      for (auto k = after.row_start[i]; k < after.row_start[i + 1]; ++k) {
        std::uint32_t a = order[i], b = order[after.partner[k]];
        const bool swapped = a > b;
        if (swapped) std::swap(a, b);
        const std::int64_t old = before.find(a, b);
        REQUIRE(old >= 0);
        const RollingHistory expected = swapped ? before.history[old].swapped() : before.history[old];
        mismatched += static_cast<std::size_t>(after.history[k].spring != expected.spring ||
                                               after.history[k].rolling != expected.rolling ||
                                               after.touching[k] != before.touching[old]);
        carried += static_cast<std::size_t>(!expected.empty());
      }
    CHECK(mismatched == 0);
    CHECK(carried > 1000);
  }
}

TEST_CASE("a second law's history goes through the checkpoint's datasets, one per field", "[history]") {
  const auto dir = test::scratch_dir("contact_histories");
  std::vector<RollingHistory> records;
  for (int q = 0; q < 7; ++q) records.push_back({Vec3(q, -q, 0.5 * q), Vec3(1.0 / (q + 1), q * q, -2.0)});
  {
    auto f = h5::File::create((dir / "c.h5").string());
    f.create_group("/contacts");
    write_histories(f, "/contacts", records);
    f.commit();
  }
  auto f = h5::File::open((dir / "c.h5").string());
  CHECK(f.exists("/contacts/spring"));
  CHECK(f.exists("/contacts/rolling"));
  const auto back = read_histories<RollingHistory>(f, "/contacts", records.size(), "c.h5");
  REQUIRE(back.size() == records.size());
  for (std::size_t q = 0; q < records.size(); ++q) {
    CHECK(back[q].spring == records[q].spring);
    CHECK(back[q].rolling == records[q].rolling);
  }
  CHECK_THROWS_WITH(read_histories<RollingHistory>(f, "/contacts", records.size() + 1, "c.h5"),
                    Catch::Contains("not the 8 contacts"));
}
