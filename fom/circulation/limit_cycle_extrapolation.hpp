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
  LimitCycleExtrapolationSettings settings_;
  std::vector<std::vector<double>> states_;  ///< the last four beat starts, oldest first
  double last_ratio_ = 0.0;
};

}  // namespace heartemu::circulation
