// The contact law as a pure function, against closed-form answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "contact/pair_forces.hpp"
#include "contact/pair_law.hpp"
#include "contact/spring_dashpot.hpp"
#include "core/random.hpp"

using namespace flatchute;

TEST_CASE("derived stiffness satisfies the paper's equal-duration relation", "[contact]") {
  const ContactInputs in{2e5, 0.972, 0.25, 0.33};
  const PairLaw law = derive_pair_law(in);
  const double pi2 = std::numbers::pi * std::numbers::pi;
  const double ln_en = std::log(in.restitution_normal), ln_et = std::log(in.restitution_tangential);
  CHECK(7 * law.k_t * (pi2 + ln_en * ln_en) == Approx(2 * in.stiffness_normal * (pi2 + ln_et * ln_et)));
  // Normal and tangential damped oscillators (masses m and 2m/7) have the same half period.
  const double m = 0.5;
  const ContactCoefficients c = coefficients(law, std::sqrt(m));
  const double wn = std::sqrt(c.k_n / m - std::pow(c.gamma_n / (2 * m), 2));
  const double mt = 2 * m / 7;
  const double wt = std::sqrt(c.k_t / mt - std::pow(c.gamma_t / (2 * mt), 2));
  CHECK(wt == Approx(wn).epsilon(1e-12));
  CHECK(std::numbers::pi / wn == Approx(contact_duration(in, m)).epsilon(1e-12));
  // e = exp(-γ t_c / 2m)
  CHECK(std::exp(-c.gamma_n / (2 * m) * std::numbers::pi / wn) == Approx(in.restitution_normal).epsilon(1e-12));
  CHECK(std::exp(-c.gamma_t / (2 * mt) * std::numbers::pi / wt) == Approx(in.restitution_tangential).epsilon(1e-12));
}

TEST_CASE("elastic limit: e = 1 gives no damping and 7 k_t = 2 k_n", "[contact]") {
  const PairLaw law = derive_pair_law({1e5, 1.0, 1.0, 0.5});
  CHECK(law.gamma_n_factor == 0.0);
  CHECK(law.gamma_t_factor == 0.0);
  CHECK(7 * law.k_t == Approx(2 * law.k_n));
}

TEST_CASE("normal force: spring plus dashpot, along the normal, pushing i away from j", "[contact]") {
  const ContactCoefficients c{1000, 300, 5, 2, 0.5};
  Vec3 spring = Vec3::Zero();
  const Vec3 n(0, 0, 1);
  const ContactForce f = linear_spring_dashpot(c, {n, 0.01, Vec3(0, 0, 0.2), Vec3(0, 0, 0.2) * 1e-4}, spring);
  CHECK(f.force_on_i.z() == Approx(-(1000 * 0.01 + 5 * 0.2)));
  CHECK(f.force_on_i.x() == 0.0);
  CHECK(f.force_on_i.y() == 0.0);
  CHECK(f.torque_per_radius.norm() == 0.0);
}

TEST_CASE("tangential spring is turned into the tangent plane, keeping its length", "[contact]") {
  const ContactCoefficients c{1000, 300, 0, 0, 100};
  Vec3 spring(0.003, 0, 0.004);  // tilted out of the plane z = 0 of normal (0,0,1)
  const double before = spring.norm();
  linear_spring_dashpot(c, {Vec3(0, 0, 1), 0.01, Vec3::Zero(), Vec3::Zero()}, spring);
  CHECK(spring.z() == 0.0);
  CHECK(spring.norm() == Approx(before).epsilon(1e-14));
  CHECK(spring.x() > 0);
}

TEST_CASE("Coulomb cone: a sliding contact sits on the cone, spring included", "[contact]") {
  const ContactCoefficients c{1000, 300, 5, 2, 0.3};
  Vec3 spring(0.02, 0.01, 0);
  const Vec3 n(0, 0, 1);
  const ContactForce f = linear_spring_dashpot(c, {n, 0.01, Vec3(3, 1, 0.1), Vec3(3, 1, 0.1) * 1e-4}, spring);
  const double fn = std::abs(f.force_on_i.dot(n));
  const Vec3 ft = f.force_on_i - f.force_on_i.dot(n) * n;
  CHECK(ft.norm() == Approx(0.3 * fn).epsilon(1e-12));
  CHECK(c.k_t * spring.norm() == Approx(0.3 * fn).epsilon(1e-12));
  CHECK(ft.dot(Vec3(3, 1, 0)) < 0);  // friction opposes the sliding of i relative to j
  // torque per radius = -n × F_t(on j) = n × F_t(on i)
  CHECK((f.torque_per_radius - n.cross(ft)).norm() == Approx(0.0).margin(1e-12));
}

TEST_CASE("below the cone the tangential force is k_t s + γ_t v_t with s = ∫ v_t dt", "[contact]") {
  const ContactCoefficients c{1000, 300, 5, 2, 10};
  Vec3 spring = Vec3::Zero();
  const Vec3 vt(0.01, -0.02, 0);
  // The spring grows by the tangential part of the step's displacement only.
  const ContactForce f = linear_spring_dashpot(c, {Vec3(0, 0, 1), 0.01, vt, vt * 1e-3 + Vec3(0, 0, 0.5)}, spring);
  CHECK((spring - vt * 1e-3).norm() == Approx(0.0).margin(1e-15));
  const Vec3 expected_on_j = 300 * spring + 2 * vt;
  CHECK((f.force_on_i.head<2>() + expected_on_j.head<2>()).norm() == Approx(0.0).margin(1e-13));
}

TEST_CASE("no touching pair fails the single-precision screen, and its margin stays thin", "[contact]") {
  // Pairs just touching in double precision, anywhere in the paper's channel and far above it
  // (z up to 60 D), across the periodic boundary too, packed as the integration step packs them.
  const float length = 20.0f, width = 68.0f;
  const double skin = 0.3, z_top = 60.0;
  const float margin = PairForces::screen_margin(Channel{20.0, 68.0, false}, {0.5, z_top}, skin);
  auto pack = [](double x, double y, double z, double d) {
    return PairForces::PackedGrain{static_cast<float>(x), static_cast<float>(y), static_cast<float>(z),
                                   static_cast<float>(0.5 * d)};
  };
  double worst_excess = 0;  // largest (float separation − r_i − r_j) seen (D)
  bool all_pass = true;
  for (std::uint64_t q = 0; q < 200000; ++q) {
    double u[4], w[4];
    uniform4(3, RandomPurpose::position, q, 0, u);
    uniform4(3, RandomPurpose::position, q, 1, w);
    const double di = 0.9 + 0.2 * u[3], dj = 0.9 + 0.2 * w[3];
    // a near the channel's far corners half the time, where the rounding is coarsest
    const double xi = q % 2 ? 20.0 * u[0] : 20.0 - 1e-3 * u[0], yi = q % 2 ? 68.0 * u[1] : 68.0 - 0.6 * u[1];
    const double zi = 0.6 + (z_top - 1.2) * u[2];
    const double phi = 2 * std::numbers::pi * w[0], cos_t = 2 * w[1] - 1, sin_t = std::sqrt(1 - cos_t * cos_t);
    const double s = 0.5 * (di + dj) * (1 - 1e-12);  // touching in double
    double xj = xi + s * sin_t * std::cos(phi);
    const double yj = yi + s * sin_t * std::sin(phi), zj = zi + s * cos_t;
    xj = xj >= 20.0 ? xj - 20.0 : (xj < 0 ? xj + 20.0 : xj);
    const PairForces::PackedGrain a = pack(xi, yi, zi, di), b = pack(xj, yj, zj, dj);
    const float sep2 = PairForces::separation2(a, b, length, width, false);
    const float reach = a.r + b.r + margin;
    all_pass = all_pass && sep2 < reach * reach;
    worst_excess = std::max(worst_excess, std::sqrt(double{sep2}) - (double{a.r} + double{b.r}));
  }
  CAPTURE(worst_excess, margin);
  CHECK(all_pass);
  CHECK(worst_excess < 0.5 * margin);  // the margin is twice the bound, and the bound holds
  CHECK(worst_excess > 0);             // rounding does lengthen some separations: the margin is needed
  CHECK(margin < 1e-4f);               // thin: pairs a little apart do not pass
}
