#include "training/train/ru_oracle.hpp"

namespace heartemu::training {

RuPermissivityOracle::RuPermissivityOracle(const surrogate::EmulatedCase& ec, double dt) : dt_(dt) {
  for (std::size_t c = 0; c < ec.walls.size(); ++c) {
    chambers_.push_back({ec.walls[c].rdq20, ec.queries[c].calcium, ec.queries[c].segment_times, {}});
  }
}

double RuPermissivityOracle::operator()(std::size_t c, double t, double lambda) {
  Chamber& ch = chambers_[c];
  const double SL = ch.p.SL0 * lambda;
  const bool start = ch.segments.empty();
  double P = 0.0;
  for (std::size_t i = 0; i < ch.times.size(); ++i) {
    const double ca = (*ch.calcium)(t - ch.times[i]);
    if (start) {
      ch.segments.emplace_back(ch.p, ca, SL);
    } else if (t != 0.0) {
      ch.segments[i].step(dt_, cell::rdq20_calcium_binding_rate(SL, ch.p) * ca);
    }
    P += ch.segments[i].permissivity();
  }
  return P / static_cast<double>(ch.times.size());
}

}  // namespace heartemu::training
