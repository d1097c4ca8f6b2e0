#pragma once
/// @file ru_oracle.hpp
/// The "perfect network" of an emulated case: the FOM's own regulatory units (RDQ20-MF, 16 states per
/// wall segment, lumped::RuSegmentStepper, BDF2 at the emulator's step as the FOM's partitioned
/// scheme) of every segment of every chamber, stepped online from the live fibre stretch. Plugged
/// into surrogate::QueryOptions::prescribed_permissivity, the emulator's exact part then reproduces
/// the FOM (the oracle test, tests/surrogate/verify_permissivity_oracle.cpp) and can be perturbed to
/// measure how the closed loop answers to permissivity errors (permissivity_sensitivity.hpp).

#include <memory>
#include <vector>

#include "fom/lumped/ru_implicit.hpp"
#include "surrogate/emulator_setup.hpp"

namespace heartemu::training {

class RuPermissivityOracle {
 public:
  RuPermissivityOracle(const surrogate::EmulatedCase& ec, double dt);
  /// P̄ of chamber c (model order) at time t [s] at fibre stretch λ: the first call of a chamber starts
  /// its segments at the RDQ20 steady state; later calls step them to t, except at t = 0 (the start
  /// of a query, which asks for the initial P̄ before its first step): so a copy of an oracle that
  /// ended a query continues it in a query warm-started from that query's final state.
  double operator()(std::size_t c, double t, double lambda);

 private:
  struct Chamber {
    cell::Rdq20Parameters p;
    std::shared_ptr<const lumped::PeriodicCalcium> calcium;
    std::vector<double> times;
    std::vector<lumped::RuSegmentStepper> segments;
  };
  std::vector<Chamber> chambers_;
  double dt_;
};

}  // namespace heartemu::training
