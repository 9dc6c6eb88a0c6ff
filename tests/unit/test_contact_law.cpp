// The contact law as a pure function, against closed-form answers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "contact/pair_law.hpp"
#include "contact/spring_dashpot.hpp"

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
