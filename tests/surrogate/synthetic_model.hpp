#pragma once
// A small emulator with seeded random weights over the lumped base case (tests only): it pumps
// weakly, but it exercises every code path of a query without a trained model.
#include <fstream>
#include <random>
#include <sstream>

#include "surrogate/emulator_model.hpp"

namespace heartemu::surrogate::synthetic {

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// steady: every chamber also takes the quasi-steady RU permissivity (ChamberNet::steady_input).
inline EmulatorModel synthetic_model(unsigned seed = 5, bool steady = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-0.5, 0.5);
  EmulatorModel m;
  m.name = "synthetic";
  m.kind = "lumped";
  m.case_label = "cases/lumped/rdq20_E.toml";
  m.base_case = read_file(std::string(HEARTEMU_SOURCE_DIR) + "/cases/lumped/rdq20_E.toml");
  m.dt = 1e-3;
  m.inputs = {{"lumped.rdq20.Koff", "1/s", 3.2, 5.0, 4.0, "Ca unbinding"},
              {"lumped.AV_delay", "s", 0.14, 0.18, 0.16, "PR"}};
  for (const char* X : {"LV", "RV", "LA", "RA"}) {
    ChamberNet c;
    c.name = X;
    const bool ventricle = X[1] == 'V';
    if (ventricle) {
      c.theta = {"lumped.rdq20.Koff"};
      c.activation = {{"lumped.AV_delay", 1.0}};
    }
    c.permissivity_scale = 0.3;
    c.drive_scale = 3.0;
    c.latent = 3;
    c.harmonics = 2;
    c.decays = {0.02, 0.1};
    c.steady_input = steady;
    int cols = c.input_size();
    for (int rows : {8, 2 * c.latent}) {
      DenseLayer L;
      L.rows = rows;
      L.cols = cols;
      for (int i = 0; i < rows * cols; ++i) L.W.push_back(U(rng));
      for (int i = 0; i < rows; ++i) L.b.push_back(0.1 * U(rng));
      c.layers.push_back(L);
      cols = rows;
    }
    m.chambers.push_back(c);
  }
  m.dataset = {{"design_name", "none"}};
  m.errors["validation"]["EDV_LV.max_rel"] = 0.01;
  return m;
}

}  // namespace heartemu::surrogate::synthetic
