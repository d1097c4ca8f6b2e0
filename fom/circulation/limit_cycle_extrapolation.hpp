#pragma once
/// @file limit_cycle_extrapolation.hpp
/// Acceleration of the approach to a limit cycle: the beat-to-beat map s_{k+1} = Φ(s_k) of a
/// periodically driven heart (the state at every beat start) converges to its fixed point s* at the
/// rate of its slowest mode, e.g. 0.93 per beat for the lumped heart at column E (the blood-volume
/// redistribution between the systemic and pulmonary compartments), so a tolerance of 1e-4 on the
/// beat-to-beat change takes ~60 beats and still leaves s* about r/(1 − r) ≈ 13 changes away. Once
/// one mode dominates, the differences Δ_k = s_k − s_{k−1} are parallel and shrink by a constant
/// ratio r, and s* = s_k + r/(1 − r) Δ_k (Aitken's δ² process, applied along that mode; Brezinski &
/// Redivo Zaglia, "Extrapolation Methods", North-Holland 1991, §1.3). The extrapolator watches the
/// beat starts and proposes s* only when that is the case: the last two ratios agree to
/// `ratio_agreement` and the last three differences are parallel to `min_cosine`, in the scaled
/// norm of the convergence test. The caller restarts its integrator there and keeps its own
/// convergence test (the beats after the jump must still change by less than the tolerance), and
/// should check that the jump helped (the next change well below the last one) and undo it if not.

#include <vector>

namespace heartemu::circulation {

struct LimitCycleExtrapolationSettings {
  double min_ratio = 0.5;          ///< slower modes only (a fast one is converged in a few beats anyway)
  double max_ratio = 0.99;         ///< r/(1 − r) ≤ 99: no jump on a near-neutral mode
  double ratio_agreement = 2e-3;   ///< |r_k − r_{k−1}| ≤ this
  double min_cosine = 0.999;       ///< consecutive differences parallel
  /// No jump longer than this (scaled max norm): farther from the cycle the beat map is not linear
  /// (near the lumped heart's alternans a jump of 0.12 landed in a period-2 orbit).
  double max_jump = 0.1;
  /// Also oscillating modes: differences antiparallel (cosine ≤ −min_cosine) with a ratio r in
  /// [−max_oscillating_ratio, −min_ratio]. Next to a period-doubling (the lumped heart's alternans)
  /// the slowest mode of the beat map has a multiplier near −1; s* = s_k + r/(1 − r) Δ_k holds for
  /// it as for a monotone one, and for r < −1 (an unstable cycle, which the plain beats leave for a
  /// period-2 orbit) it still lands on the period-1 cycle while the beats stay in the linear range.
  bool oscillating = false;
  double max_oscillating_ratio = 1.5;
  /// With `oscillating`, two more proposals for the alternans corner, where the plain beats leave an
  /// unstable period-1 cycle for a period-2 orbit and stay there:
  /// - a settled period-2 orbit (antiparallel differences, both ratios within period_two_ratio of −1,
  ///   however much they still drift) proposes its midpoint s_k − Δ_k/2, also beyond max_jump (at
  ///   most max_period_two_jumps such long jumps per run): the period-1 cycle lies near it (a
  ///   period-doubling leaves the period-1 branch in place). From there the beats leave the cycle
  ///   again, along the unstable mode and the slow monotone one together, which one ratio does not
  ///   describe; so
  /// - two modes: the minimal polynomial λ² + c₁λ + c₀ of the last four differences (least squares
  ///   of Δ_{j+2} + c₁Δ_{j+1} + c₀Δ_j = 0, j = 0, 1; its relative residual ≤ two_mode_residual) gives
  ///   s* = (c₀ s_{k−2} + c₁ s_{k−1} + s_k) / (1 + c₁ + c₀), exact for a linear beat map with two modes
  ///   whether they decay or grow (minimal polynomial extrapolation, Sidi, "Vector Extrapolation
  ///   Methods with Applications", SIAM 2017, ch. 1). Its roots (real, in [−max_oscillating_ratio,
  ///   max_ratio], or a complex pair of modulus ≤ max_oscillating_ratio) are the two multipliers;
  ///   last_ratio() then reports the larger one in modulus.
  double period_two_ratio = 0.02;
  /// Midpoints beyond max_jump per run: deep in the alternans the beats return to the period-2 orbit
  /// from any midpoint (the cycle's multiplier is far below −1 and the midpoint far from it).
  int max_period_two_jumps = 2;
  double two_mode_residual = 0.05;
};

class LimitCycleExtrapolation {
 public:
  explicit LimitCycleExtrapolation(LimitCycleExtrapolationSettings settings = {}) : settings_(settings) {}
  /// The state s at a beat start and the scale of each entry (the convergence test's magnitude).
  /// true: `extrapolated` holds the proposed fixed point; the history is then cleared, so the next
  /// proposal needs three more differences from the caller's restarted sequence.
  bool observe(const std::vector<double>& s, const std::vector<double>& scale, std::vector<double>& extrapolated);
  /// Forget the observed beat starts (e.g. the caller changed the state itself).
  void clear() { states_.clear(); }
  /// The ratio r of the last proposal (0 before the first).
  double last_ratio() const { return last_ratio_; }

 private:
  /// One mode (Aitken) from the last three scaled differences of the beat starts (or a period-2 midpoint).
  bool one_mode(const std::vector<std::vector<double>>& differences, const std::vector<double>& scale,
                std::vector<double>& extrapolated);
  /// Two modes (minimal polynomial) from four scaled differences (five beat starts).
  bool two_modes(const std::vector<std::vector<double>>& differences, const std::vector<double>& scale,
                 std::vector<double>& extrapolated);
  LimitCycleExtrapolationSettings settings_;
  std::vector<std::vector<double>> states_;  ///< the last five beat starts, oldest first
  double last_ratio_ = 0.0;
  int period_two_jumps_ = 0;
};

/// The jumps of one run, around a LimitCycleExtrapolation (shared by the FOM's run_beats and the
/// emulator's queries). At every beat end the caller asks undo() first, then, unless undone or
/// converged, jump(). The first beat after a jump relaxes the fast modes it excites; the second
/// must change the state less than r² × the change before the jump (what two more plain beats would
/// have left) or less than the tolerance, else undo() says to go back to before() (the beat start
/// the jump left) with the scheme restarted there, and no jump follows in this run.
class LimitCycleJumps {
 public:
  explicit LimitCycleJumps(LimitCycleExtrapolationSettings settings = {}) : extrapolation_(settings) {}
  /// `change`: the beat's change of the state (the convergence test's measure).
  bool undo(double change, double tolerance);
  /// true: move the state to `target` (and the scheme's history with it).
  bool jump(const std::vector<double>& s, const std::vector<double>& scale, double change, std::vector<double>& target);
  const std::vector<double>& before() const { return before_; }
  /// The ratio r of the last jump (0 before the first).
  double last_ratio() const { return extrapolation_.last_ratio(); }
  int jumps() const { return jumps_; }
  int undone() const { return undone_; }

 private:
  LimitCycleExtrapolation extrapolation_;
  std::vector<double> before_;
  double change_before_ = 0.0;
  bool checking_ = false, off_ = false;
  int beats_since_ = 0, jumps_ = 0, undone_ = 0;
};

}  // namespace heartemu::circulation
