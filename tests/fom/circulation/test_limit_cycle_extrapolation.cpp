// circulation::LimitCycleExtrapolation (fom/circulation/limit_cycle_extrapolation.hpp) on linear beat
// maps s_{k+1} = s* + A (s_k − s*) whose modes are known: with one slow mode (0.93, the lumped heart's
// at column E) and a fast one it proposes s* once the fast mode has decayed, to the accuracy the fast
// mode leaves; it proposes nothing for an alternating (period-2) mode, for two slow modes whose mix
// still turns the differences, or for a jump longer than max_jump. With `oscillating` (the
// emulator's queries): negative multipliers, two modes at once, and the way out of a period-2 orbit
// (a nonlinear map) to the unstable period-1 cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fom/circulation/limit_cycle_extrapolation.hpp"

using heartemu::circulation::LimitCycleExtrapolation;
using heartemu::circulation::LimitCycleExtrapolationSettings;

namespace {

// s = s* + a1 r1^k e1 + a2 r2^k e2 with e1 = (1, 1, 0)/√2, e2 = (1, −1, 1)/√3 (not orthogonal to e1
// in the max norm the caller uses, as in a real beat map).
std::vector<double> beat(int k, double r1, double a1, double r2, double a2) {
  const double s1 = a1 * std::pow(r1, k) / std::sqrt(2.0), s2 = a2 * std::pow(r2, k) / std::sqrt(3.0);
  return {10.0 + s1 + s2, 5.0 + s1 - s2, 1.0 + s2};
}

double distance_to_fixed_point(const std::vector<double>& s) {
  return std::max({std::abs(s[0] - 10.0), std::abs(s[1] - 5.0), std::abs(s[2] - 1.0)});
}

}  // namespace

TEST(LimitCycleExtrapolation, JumpsToTheFixedPointAlongOneSlowMode) {
  LimitCycleExtrapolation x;
  const std::vector<double> scale{10.0, 5.0, 1.0};
  std::vector<double> out;
  int k = 0;
  for (; k < 60; ++k) {
    if (x.observe(beat(k, 0.93, 0.5, 0.3, 0.5), scale, out)) break;
  }
  ASSERT_LT(k, 60);
  EXPECT_GE(k, 3);  // four beat starts at least
  EXPECT_NEAR(x.last_ratio(), 0.93, 2e-3);  // the fast mode's remainder is in it
  const double before = distance_to_fixed_point(beat(k, 0.93, 0.5, 0.3, 0.5));
  const double after = distance_to_fixed_point(out);
  std::printf("jump at beat %d: distance to the fixed point %.3g -> %.3g\n", k, before, after);
  EXPECT_LT(after, 0.02 * before);  // without the jump: 0.93^k, i.e. ~55 more beats for a factor 50
  // The history was cleared: the next proposal needs four new beat starts.
  EXPECT_FALSE(x.observe(out, scale, out));
}

TEST(LimitCycleExtrapolation, NoJumpForAlternansTwoSlowModesOrALongJump) {
  const std::vector<double> scale{10.0, 5.0, 1.0};
  std::vector<double> out;
  {  // period 2: the differences change sign every beat
    LimitCycleExtrapolation x;
    for (int k = 0; k < 40; ++k) EXPECT_FALSE(x.observe(beat(k, -0.9, 0.5, 0.3, 0.0), scale, out)) << k;
  }
  {  // 0.95 and 0.8, the faster one dominant at first: it jumps along the 0.8 mode first, then
     // along the 0.95 one; the map driven with the jumps reaches 1e-6 in a third of the beats
    auto beats_to_converge = [&](bool jumps) {
      LimitCycleExtrapolation x;
      double c1 = 0.05, c2 = 1.0;  // modal coordinates of s − s* along e1 (0.95) and e2 (0.8)
      auto state = [&] { return std::vector<double>{10.0 + c1 / std::sqrt(2.0) + c2 / std::sqrt(3.0),
                                                    5.0 + c1 / std::sqrt(2.0) - c2 / std::sqrt(3.0), 1.0 + c2 / std::sqrt(3.0)}; };
      for (int k = 0; k < 1000; ++k) {
        if (distance_to_fixed_point(state()) < 1e-6) return k;
        std::vector<double> out;
        if (jumps && x.observe(state(), scale, out)) {
          // back to modal coordinates (the jump stays in the span of e1, e2)
          c2 = std::sqrt(3.0) * (out[2] - 1.0);
          c1 = std::sqrt(2.0) * (out[0] - 10.0 - c2 / std::sqrt(3.0));
          EXPECT_NEAR(out[1], 5.0 + c1 / std::sqrt(2.0) - c2 / std::sqrt(3.0), 1e-12);
        }
        c1 *= 0.95, c2 *= 0.8;
      }
      return 1000;
    };
    const int plain = beats_to_converge(false), accelerated = beats_to_converge(true);
    std::printf("two slow modes: %d beats without jumps, %d with\n", plain, accelerated);
    EXPECT_LT(3 * accelerated, plain);
  }
  {  // a single slow mode, but the jump it asks for is longer than max_jump until the state is near
    LimitCycleExtrapolationSettings s;
    s.max_jump = 1e-3;
    LimitCycleExtrapolation x(s);
    int first = -1;
    for (int k = 0; k < 200 && first < 0; ++k) {
      if (x.observe(beat(k, 0.93, 0.5, 0.3, 0.0), scale, out)) first = k;
    }
    ASSERT_GE(first, 0);
    // gain r/(1 − r) = 13.3 times the scaled change 0.5·0.07·0.93^k/√2 (entry 0) ≤ 1e-3
    EXPECT_LE(13.3 * 0.5 * 0.07 * std::pow(0.93, first - 1) / std::sqrt(2.0) / 10.0, 1.05e-3);
    EXPECT_GT(first, 20);
  }
}

// settings.oscillating: a mode whose multiplier is negative (next to a period-doubling, the lumped
// heart's alternans). Stable (r = −0.9) or unstable (r = −1.05, which plain beats leave for a
// period-2 orbit) alike, the jump lands on the fixed point (here at the fifth beat start, by the two
// modes −0.9 or −1.05 and 0.3 together; one mode would wait for the fast one to decay); the ratio it
// reports is the multiplier.
TEST(LimitCycleExtrapolation, OscillatingModesStableOrUnstable) {
  const std::vector<double> scale{10.0, 5.0, 1.0};
  LimitCycleExtrapolationSettings s;
  s.oscillating = true;
  for (double r : {-0.9, -1.05}) {
    LimitCycleExtrapolation x(s);
    std::vector<double> out;
    int k = 0;
    for (; k < 40; ++k) {
      if (x.observe(beat(k, r, 1e-3, 0.3, 0.5), scale, out)) break;
    }
    ASSERT_LT(k, 40) << r;
    EXPECT_NEAR(x.last_ratio(), r, 2e-3) << r;
    const double before = distance_to_fixed_point(beat(k, r, 1e-3, 0.3, 0.5)), after = distance_to_fixed_point(out);
    std::printf("multiplier %g: jump at beat %d, distance to the fixed point %.3g -> %.3g\n", r, k, before, after);
    EXPECT_LT(after, 0.05 * before) << r;
  }
  // Off by default (the FOM's run_beats), and not beyond max_oscillating_ratio.
  std::vector<double> out;
  LimitCycleExtrapolation plain;
  s.max_oscillating_ratio = 1.02;
  LimitCycleExtrapolation bounded(s);
  for (int k = 0; k < 40; ++k) {
    EXPECT_FALSE(plain.observe(beat(k, -0.9, 1e-3, 0.3, 0.5), scale, out)) << k;
    EXPECT_FALSE(bounded.observe(beat(k, -1.05, 1e-3, 0.3, 0.5), scale, out)) << k;
  }
}

// Two modes at once (settings.oscillating): the unstable oscillating mode of the alternans corner
// (−1.25) with the slow monotone one (0.93, the volume redistribution), whose mix no single ratio
// describes. Five beat starts of a linear map with these two modes give the fixed point exactly (the
// minimal polynomial λ² + c₁λ + c₀ has the two multipliers as roots), as they do for a complex pair
// (a spiral, modulus 0.9). Without `oscillating` nothing is proposed.
TEST(LimitCycleExtrapolation, TwoModesFromFiveBeatStarts) {
  const std::vector<double> scale{10.0, 5.0, 1.0};
  LimitCycleExtrapolationSettings s;
  s.oscillating = true;
  {
    LimitCycleExtrapolation x(s), plain;
    std::vector<double> out;
    int k = 0;
    for (; k < 40; ++k) {
      EXPECT_FALSE(plain.observe(beat(k, -1.25, 1e-3, 0.93, 0.02), scale, out)) << k;
      if (x.observe(beat(k, -1.25, 1e-3, 0.93, 0.02), scale, out)) break;
    }
    EXPECT_EQ(k, 4);  // the fifth beat start
    EXPECT_NEAR(x.last_ratio(), -1.25, 1e-9);
    EXPECT_LT(distance_to_fixed_point(out), 1e-12);
  }
  {  // s − s* = 0.01 · 0.9^k (cos 2.5k e1 + sin 2.5k e2)
    auto spiral = [](int k) {
      const double a = 0.01 * std::pow(0.9, k), c = a * std::cos(2.5 * k), d = a * std::sin(2.5 * k);
      return std::vector<double>{10.0 + c / std::sqrt(2.0) + d / std::sqrt(3.0), 5.0 + c / std::sqrt(2.0) - d / std::sqrt(3.0),
                                 1.0 + d / std::sqrt(3.0)};
    };
    LimitCycleExtrapolation x(s);
    std::vector<double> out;
    int k = 0;
    for (; k < 40; ++k) {
      if (x.observe(spiral(k), scale, out)) break;
    }
    EXPECT_EQ(k, 4);
    EXPECT_NEAR(x.last_ratio(), -0.9, 1e-9);  // the modulus, with the sign of the real part (cos 2.5 < 0)
    EXPECT_LT(distance_to_fixed_point(out), 1e-12);
  }
  {  // a root beyond max_oscillating_ratio: no proposal
    s.max_oscillating_ratio = 1.2;
    LimitCycleExtrapolation x(s);
    std::vector<double> out;
    for (int k = 0; k < 12; ++k) EXPECT_FALSE(x.observe(beat(k, -1.25, 1e-3, 0.93, 0.02), scale, out)) << k;
  }
}

// The alternans corner end to end (LimitCycleJumps): a nonlinear beat map whose fixed point is
// unstable (multiplier −1.2) and whose beats settle into a stable period-2 orbit of amplitude ~1,
//   u' = −1.2 u + 0.1 u² + 0.2 u³,  w' = 0.9 w + 0.05 u²   (s = (10 + u, 5 + w, 1 + u/2)).
// Its midpoint is 0.02-0.05 from the fixed point (the u² term makes the orbit asymmetric); from there
// the two-mode jumps reach the period-1 cycle to 1e-8, reported with its multiplier −1.2. Without
// the midpoint (max_period_two_jumps = 0) the beats stay in the period-2 orbit.
TEST(LimitCycleExtrapolation, FromAPeriodTwoOrbitToTheUnstableCycle) {
  const std::vector<double> scale{10.0, 5.0, 1.0};
  auto run = [&](int midpoints, double& ratio) {
    LimitCycleExtrapolationSettings s;
    s.oscillating = true;
    s.max_period_two_jumps = midpoints;
    heartemu::circulation::LimitCycleJumps jumps(s);
    double u = 0.05, w = 0.0;
    std::vector<double> state{10.0 + u, 5.0 + w, 1.0 + 0.5 * u}, target;
    for (int k = 1; k <= 400; ++k) {
      const double un = -1.2 * u + 0.1 * u * u + 0.2 * u * u * u;
      w = 0.9 * w + 0.05 * u * u;
      u = un;
      const std::vector<double> next{10.0 + u, 5.0 + w, 1.0 + 0.5 * u};
      double change = 0.0;
      for (int i = 0; i < 3; ++i) change = std::max(change, std::abs(next[i] - state[i]) / scale[i]);
      state = next;
      if (jumps.undo(change, 1e-9)) {
        state = jumps.before();
      } else if (change < 1e-9) {
        ratio = jumps.last_ratio();
        return k;
      } else if (jumps.jump(state, scale, change, target)) {
        state = target;
      }
      u = state[0] - 10.0, w = state[1] - 5.0;
    }
    return 401;
  };
  double ratio = 0.0;
  const int beats = run(2, ratio);
  std::printf("period-2 orbit -> period-1 cycle in %d beats, multiplier %.4f\n", beats, ratio);
  EXPECT_LT(beats, 120);
  EXPECT_NEAR(ratio, -1.2, 0.01);
  EXPECT_EQ(run(0, ratio), 401);
}
