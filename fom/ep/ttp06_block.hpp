#pragma once
/// @file ttp06_block.hpp
/// The TTP06 Rush–Larsen step of fom/cell/ttp06.cpp (`ttp06_rush_larsen_step`, ten Tusscher & Panfilov
/// 2006, CellML encoding) over a block of nodes in structure-of-arrays layout, written so that the
/// compiler vectorises it across the nodes (SIMD exp/log from glibc's libmvec; an AVX2 clone chosen at
/// run time where the CPU has it). Same equations, parameters (cell::Ttp06Parameters) and update (gates
/// exponential, V and concentrations forward Euler, stimulus carried by K+): agrees with the node-wise
/// step to rounding (test_ionic_field.cpp: 1e-12 relative). Used by IonicField::react, the monodomain's
/// reaction (docs/models/electrophysiology.md §2, §6).

#include <cstddef>

#include "fom/cell/ttp06.hpp"

namespace heartemu::ep {

/// Nodes per block.
inline constexpr std::size_t kTtp06Block = 32;

/// Advances n ≤ kTtp06Block nodes by dt [ms] in place: y[s * kTtp06Block + k] is state s (ttp06
/// StateIndex order) of node k, i_stim[k] the stimulus [pA/pF]. Entries k ≥ n are ignored.
void ttp06_rush_larsen_block(const cell::Ttp06Parameters& p, double* y, std::size_t n, double dt,
                             const double* i_stim);

}  // namespace heartemu::ep
