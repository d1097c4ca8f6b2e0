#pragma once
/// @file ru_response.hpp
/// The FOM's regulatory units (RDQ20-MF, 16 states per wall segment) of one emulated chamber driven
/// by a prescribed periodic fibre-stretch history: the mean raw permissivity P̄(t) they produce. Used
/// to augment the emulator's training set with RU responses to stretch histories and RU parameters
/// that no lumped-heart run visited (the RU do not feel the crossbridges or the load, so such a
/// response is exactly what the FOM's RU would give under that stretch history), and by the oracle
/// test. Scheme: BDF2 at dt (implicit Euler on the first step), as the FOM's partitioned scheme.

#include <vector>

#include "surrogate/latent_chamber.hpp"

namespace heartemu::training {

/// P̄ at t = k dt, k = 0..steps-1, of the last of `beats` beats; λ[k] the stretch at t = k dt of every
/// beat. The segments start at the RDQ20 steady state at t = 0 and λ[0]. With substeps > 1 each step
/// is taken in that many BDF2 steps, λ linear in between (the FOM's RU step is lumped.dt, 1 ms: at a
/// coarser emulator step a response at dt alone is less accurate and its Newton may fail).
std::vector<double> ru_permissivity(const surrogate::ChamberWall& wall, const surrogate::ChamberQuery& query,
                                    const std::vector<double>& lambda, double dt, int beats, int substeps = 1);

}  // namespace heartemu::training
