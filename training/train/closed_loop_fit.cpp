#include "training/train/closed_loop_fit.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "core/errors.hpp"
#include "core/parallel_for.hpp"
#include "core/text_format.hpp"
#include "fom/circulation/circulation_parameters.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/latent_chamber.hpp"
#include "surrogate/query_parallel.hpp"

namespace heartemu::training {

namespace {

/// One weight of a chamber's network (layer index into ChamberNet::layers).
struct Weight {
  std::size_t chamber = 0;
  std::size_t layer = 0;
  bool bias = false;
  std::size_t index = 0;
};

double& weight(surrogate::ChamberNet& net, const Weight& w) {
  auto& L = net.layers[w.layer];
  return w.bias ? L.b[w.index] : L.W[w.index];
}
double& weight(surrogate::EmulatorModel& m, const Weight& w) { return weight(m.chambers[w.chamber], w); }

/// c with c·y = blood volume held by chambers and compliances (circulation::Network::total_volume,
/// linear in y), over the `size` entries of a QueryResult::final_state (latent states: 0).
std::vector<double> volume_gradient(const surrogate::EmulatorModel& model, const std::vector<std::string>& overrides,
                                    std::size_t size) {
  const surrogate::EmulatedCase ec = surrogate::emulated_case(model, overrides);
  std::map<std::string, std::shared_ptr<const circulation::ChamberModel>> chambers;
  for (std::size_t c = 0; c < model.chambers.size(); ++c) {
    chambers[model.chambers[c].name] = std::make_shared<const surrogate::EmulatedChamber>(model.chambers[c].name, ec.walls[c]);
  }
  const circulation::Network network = circulation::build_network(ec.setup.description, ec.setup.circulation, chambers);
  std::vector<double> c(size, 0.0), e(network.n_states(), 0.0);
  for (std::size_t i = 0; i < network.n_states(); ++i) {
    e[i] = 1.0;
    c[i] = network.total_volume(e.data());
    e[i] = 0.0;
  }
  return c;
}

/// A biomarker that is an extreme of a recorded column (EDV = max V, ESV = min V, pmax = max p,
/// Qmax = max Q; core/hemodynamic_biomarkers.hpp); empty column for any other.
struct Extreme {
  std::string column;
  bool maximum = true;
};
Extreme extreme_of(const std::string& b) {
  auto tail = [&](std::size_t n) { return b.substr(n); };
  if (b.rfind("EDV_", 0) == 0) return {"V_" + tail(4), true};
  if (b.rfind("ESV_", 0) == 0) return {"V_" + tail(4), false};
  if (b.rfind("pmax_", 0) == 0) return {"p_" + tail(5), true};
  if (b.rfind("Qmax_", 0) == 0) return {"Q_" + tail(5), true};
  return {};
}

/// A sample's emulator at its limit cycle: the state at a beat start, the biomarkers (options order)
/// and after them the volume-trace points of the fitted chambers (ClosedLoopFitOptions::trace_weight).
struct CycleState {
  bool ok = false;
  std::vector<double> state;
  std::vector<double> B;
};

std::vector<double> biomarker_values(const surrogate::QueryResult& q, const std::vector<std::string>& names) {
  std::vector<double> B;
  for (const auto& b : names) {
    const auto it = q.biomarkers.find(b);
    if (it == q.biomarkers.end()) throw InputError("closed-loop fit: no biomarker " + b + " in a query");
    B.push_back(it->second);
  }
  return B;
}

class ClosedLoopFit {
 public:
  ClosedLoopFit(TrainingSet& set, const ClosedLoopFitOptions& o, std::ostream& progress)
      : set_(set), o_(o), progress_(progress) {
    for (const auto& name : o.chambers) {
      const std::size_t c = set.model.chamber_index(name);  // InputError for an unknown chamber
      fit_chambers_.push_back(c);
      const auto& layers = set.model.chambers[c].layers;
      if (o.layers < 1 || static_cast<std::size_t>(o.layers) > layers.size()) {
        throw InputError("closed-loop fit: layers must be 1 .. " + std::to_string(layers.size()) + " for chamber " + name);
      }
      for (std::size_t l = layers.size() - static_cast<std::size_t>(o.layers); l < layers.size(); ++l) {
        for (std::size_t k = 0; k < layers[l].W.size(); ++k) weights_.push_back({c, l, false, k});
        for (std::size_t k = 0; k < layers[l].b.size(); ++k) weights_.push_back({c, l, true, k});
      }
    }
    for (std::size_t s = 0; s < set.split.size(); ++s) {
      if (set.sample_index[s] < 0 && set.split[s] == 0) added_.push_back(s);  // teacher-forced term only
      if (set.sample_index[s] < 0 || set.split[s] == 2) continue;
      if (std::find(set.not_periodic.begin(), set.not_periodic.end(), set.sample_index[s]) != set.not_periodic.end()) continue;
      (set.split[s] == 0 || o.include_validation ? train_ : validation_).push_back(s);
    }
    for (const auto& b : o.biomarkers) {
      if (extreme_of(b).column.empty()) {
        throw InputError("closed-loop fit: biomarker " + b + " is not an EDV, ESV, pmax or Qmax");
      }
      for (std::size_t s : train_) {
        if (!set.biomarkers[s].count(b)) throw InputError("closed-loop fit: the dataset has no biomarker " + b);
      }
    }
    if (!o.biomarker_weights.empty() && o.biomarker_weights.size() != o.biomarkers.size()) {
      throw InputError("closed-loop fit: " + std::to_string(o.biomarker_weights.size()) + " biomarker weights for " +
                       std::to_string(o.biomarkers.size()) + " biomarkers");
    }
    for (double w : o.biomarker_weights) {
      if (!(w >= 0.0) || !std::isfinite(w)) throw InputError("closed-loop fit: a biomarker weight must be finite and >= 0");
    }
    if (!(o.trace_weight >= 0.0) || !std::isfinite(o.trace_weight) || o.trace_points < 1) {
      throw InputError("closed-loop fit: trace_weight must be finite and >= 0, trace_points >= 1");
    }
    if (o.trace_weight > 0.0) {
      const int steps = set.chambers.front().steps;
      if (o.trace_points > steps) throw InputError("closed-loop fit: trace_points above the " + std::to_string(steps) + " steps of a beat");
      for (int j = 0; j < o.trace_points; ++j) {
        trace_steps_.push_back(static_cast<std::size_t>(std::lround(static_cast<double>(j) * steps / o.trace_points)));
      }
      for (std::size_t c : fit_chambers_) {
        if (c >= set.volume.size()) throw InputError("closed-loop fit: the training set has no volume traces");
      }
    }
  }

  /// The limit cycles at the current weights; training samples without one are left out.
  void start_cycles() {
    states_.assign(set_.split.size(), CycleState{});
    cycles(set_.model, train_, states_);
    cycles(set_.model, validation_, states_);
    std::vector<std::size_t> kept;
    for (std::size_t s : train_) {
      if (states_[s].ok) {
        kept.push_back(s);
      } else {
        progress_ << "train: closed-loop fit: sample " << set_.sample_index[s] << " has no emulator limit cycle: left out\n";
      }
    }
    train_ = kept;
    if (train_.empty()) throw InputError("closed-loop fit: no training sample with an emulator limit cycle");
  }

  ClosedLoopFitReport run() {
    const auto start = std::chrono::steady_clock::now();
    ClosedLoopFitReport report;
    start_cycles();
    report.train_before = max_errors(train_, states_);
    report.validation_before = max_errors(validation_, states_);
    report.train_mean_before = mean_errors(train_, states_);
    // Early stopping (ClosedLoopFitOptions::early_stopping): the weights of the iteration whose
    // validation samples have the lowest biomarker objective.
    const bool early = o_.early_stopping && !validation_.empty();
    double best_validation = 0.0;
    surrogate::EmulatorModel best_model;
    std::vector<CycleState> best_states;
    if (early) {
      best_validation = validation_objective(states_);
      best_model = set_.model;
      best_states = states_;
      report.validation_objectives.push_back(best_validation);
      progress_ << "train: closed-loop fit: validation objective " << format_number(best_validation) << " at the start\n";
    }
    double phi = objective(set_.model, states_);
    report.objective_before = phi;
    say("start", phi, report.train_before, report.validation_before);
    double mu = 1e-3;
    for (int it = 1; it <= o_.iterations; ++it) {
      Eigen::MatrixXd A;
      Eigen::VectorXd g;
      try {
        normal_equations(A, g);
      } catch (const SolverError& e) {  // keep the weights accepted so far
        progress_ << "train: closed-loop fit stops at iteration " << it << ": " << e.what() << "\n" << std::flush;
        break;
      }
      bool accepted = false;
      // Up to 12 tries (μ up to 4^11 ≈ 4e6 times its start): with a dominant teacher-forced term
      // (ν = 10) six tries (μ ≤ 1) found no step that lowers Φ (docs/emulators.md §7, item 18).
      for (int attempt = 0; attempt < 12 && !accepted; ++attempt, mu *= 4.0) {
        Eigen::MatrixXd D = A;
        D.diagonal() += mu * A.diagonal() + Eigen::VectorXd::Constant(A.rows(), 1e-12 * A.diagonal().maxCoeff());
        const Eigen::VectorXd step = -D.ldlt().solve(g);
        surrogate::EmulatorModel trial = set_.model;
        for (std::size_t p = 0; p < weights_.size(); ++p) weight(trial, weights_[p]) += step[static_cast<Eigen::Index>(p)];
        std::vector<CycleState> trial_states = states_;
        cycles(trial, train_, trial_states);
        if (!std::all_of(train_.begin(), train_.end(), [&](std::size_t s) { return trial_states[s].ok; })) continue;
        const double trial_phi = objective(trial, trial_states);
        if (trial_phi < phi) {
          accepted = true;
          phi = trial_phi;
          set_.model = std::move(trial);
          cycles(set_.model, validation_, trial_states);
          states_ = std::move(trial_states);
          ++report.accepted_steps;
          if (!o_.checkpoint_path.empty()) surrogate::save_model(o_.checkpoint_path, set_.model);
          if (early) {
            const double v = validation_objective(states_);
            report.validation_objectives.push_back(v);
            progress_ << "train: closed-loop fit: validation objective " << format_number(v) << "\n";
            if (v < best_validation) {
              best_validation = v, best_model = set_.model, best_states = states_;
              report.best_iteration = it;
            }
          }
          mu = std::max(mu / 12.0, 1e-8);  // the loop's mu *= 4 follows
        }
      }
      say("iteration " + std::to_string(it) + (accepted ? "" : " (no step lowers the objective)"), phi,
          max_errors(train_, states_), max_errors(validation_, states_));
      if (!accepted) break;
    }
    if (early) {
      progress_ << "train: closed-loop fit: early stopping keeps iteration " << report.best_iteration
                << " (validation objective " << format_number(best_validation) << ")\n";
      set_.model = std::move(best_model);
      states_ = std::move(best_states);
      phi = objective(set_.model, states_);
    }
    report.objective_after = phi;
    report.train_after = max_errors(train_, states_);
    report.validation_after = max_errors(validation_, states_);
    if (!validation_.empty()) report.validation_objective_after = validation_objective(states_);
    report.train_mean_after = mean_errors(train_, states_);
    progress_ << "train: closed-loop fit: mean rel. training";
    for (std::size_t b = 0; b < o_.biomarkers.size(); ++b) {
      progress_ << " " << o_.biomarkers[b] << " " << format_number(100.0 * report.train_mean_before[b]) << "% -> "
                << format_number(100.0 * report.train_mean_after[b]) << "%";
    }
    progress_ << "\n" << std::flush;
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  std::vector<std::string> cycle_overrides(std::size_t s) const {
    std::vector<std::string> ov = set_.overrides[s];
    ov.push_back("circulation.cycle_tolerance=" + format_number(o_.cycle_tolerance));
    ov.push_back("circulation.max_beats=" + std::to_string(o_.max_beats));
    return ov;
  }

  /// The limit cycles of `samples` under `model`, warm-started from `states` where they hold one.
  void cycles(const surrogate::EmulatorModel& model, const std::vector<std::size_t>& samples, std::vector<CycleState>& states) {
    surrogate::for_each_with_emulator(model, samples.size(), o_.threads, [&](const surrogate::Emulator& e, std::size_t i) {
      const std::size_t s = samples[i];
      CycleState& cs = states[s];
      surrogate::QueryOptions q;
      q.initial_state = cs.state;
      try {
        const auto r = e.query(cycle_overrides(s), q);
        cs.ok = r.converged;
        cs.state = r.final_state;
        cs.B = biomarker_values(r, o_.biomarkers);
        append_trace(r.last_beat, cs.B);
      } catch (const SolverError&) {
        cs.ok = false;
      }
      return true;
    });
  }

  /// Residual rows per sample: the biomarkers, then K trace points per fitted chamber.
  std::size_t rows_per_sample() const { return o_.biomarkers.size() + fit_chambers_.size() * trace_steps_.size(); }
  /// The FOM's value of a sample's row r.
  double fom_value(std::size_t s, std::size_t r) const {
    const std::size_t nb = o_.biomarkers.size();
    if (r < nb) return set_.biomarkers[s].at(o_.biomarkers[r]);
    const std::size_t j = r - nb, K = trace_steps_.size();
    return set_.volume[fit_chambers_[j / K]][s][trace_steps_[j % K]];
  }
  double error(const CycleState& cs, std::size_t s, std::size_t r) const { return cs.B[r] / fom_value(s, r) - 1.0; }
  /// ω_b (ClosedLoopFitOptions::biomarker_weights).
  double omega(std::size_t b) const { return o_.biomarker_weights.empty() ? 1.0 : o_.biomarker_weights[b]; }
  /// The weight of row r in Φ's first term: ω_b, or √(τ/K) for a trace point.
  double row_weight(std::size_t r) const {
    return r < o_.biomarkers.size() ? omega(r) : std::sqrt(o_.trace_weight / static_cast<double>(trace_steps_.size()));
  }
  /// Appends V_X at the trace steps of every fitted chamber to B.
  void append_trace(const ColumnTable& beat, std::vector<double>& B) const {
    for (std::size_t c : fit_chambers_) {
      if (trace_steps_.empty()) break;
      const std::string column = "V_" + set_.model.chambers[c].name;
      if (!beat.has(column)) throw InputError("closed-loop fit: no column " + column + " in a query");
      const auto& v = beat.column(column);
      for (std::size_t k : trace_steps_) B.push_back(v.at(k));
    }
  }
  /// RMS of the relative trace errors per fitted chamber over `samples` (empty without traces).
  std::vector<double> trace_rms(const std::vector<std::size_t>& samples, const std::vector<CycleState>& states) const {
    std::vector<double> rms;
    if (trace_steps_.empty()) return rms;
    const std::size_t nb = o_.biomarkers.size(), K = trace_steps_.size();
    for (std::size_t ci = 0; ci < fit_chambers_.size(); ++ci) {
      double sum = 0.0;
      std::size_t n = 0;
      for (std::size_t s : samples) {
        if (!states[s].ok) continue;
        for (std::size_t j = 0; j < K; ++j) sum += std::pow(error(states[s], s, nb + ci * K + j), 2), ++n;
      }
      rms.push_back(n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n)));
    }
    return rms;
  }
  std::vector<double> max_errors(const std::vector<std::size_t>& samples, const std::vector<CycleState>& states) const {
    std::vector<double> m(o_.biomarkers.size(), 0.0);
    for (std::size_t s : samples) {
      if (!states[s].ok) continue;
      for (std::size_t b = 0; b < m.size(); ++b) m[b] = std::max(m[b], std::abs(error(states[s], s, b)));
    }
    return m;
  }
  std::vector<double> mean_errors(const std::vector<std::size_t>& samples, const std::vector<CycleState>& states) const {
    std::vector<double> m(o_.biomarkers.size(), 0.0);
    std::size_t n = 0;
    for (std::size_t s : samples) {
      if (!states[s].ok) continue;
      ++n;
      for (std::size_t b = 0; b < m.size(); ++b) m[b] += error(states[s], s, b);
    }
    for (double& v : m) v /= static_cast<double>(std::max<std::size_t>(n, 1));
    return m;
  }
  /// mean_{s,b} (ω_b e_{s,b})² over the validation samples (the biomarker term of Φ alone).
  double validation_objective(const std::vector<CycleState>& states) const {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t s : validation_) {
      if (!states[s].ok) return std::numeric_limits<double>::infinity();
      for (std::size_t r = 0; r < rows_per_sample(); ++r) sum += std::pow(row_weight(r) * error(states[s], s, r), 2);
      n += o_.biomarkers.size();
    }
    return n == 0 ? 0.0 : sum / static_cast<double>(n);
  }
  /// The trajectories of the teacher-forced term: the fitted samples' and the added ones of the
  /// training split (RU-augmented or closed-loop rounds, train.hpp), which have no biomarkers.
  std::vector<std::size_t> teacher_forced_trajectories() const {
    std::vector<std::size_t> all = train_;
    all.insert(all.end(), added_.begin(), added_.end());
    return all;
  }
  /// The teacher-forced weight of a chamber's squared P̄ error: ν / (steps · trajectories).
  double tf_scale(std::size_t c) const {
    return o_.mse_weight / static_cast<double>(set_.chambers[c].steps * (train_.size() + added_.size()));
  }
  double objective(const surrogate::EmulatorModel& model, const std::vector<CycleState>& states) const {
    double phi = 0.0;
    for (std::size_t s : train_) {
      for (std::size_t r = 0; r < rows_per_sample(); ++r) phi += std::pow(row_weight(r) * error(states[s], s, r), 2);
    }
    phi /= static_cast<double>(train_.size() * o_.biomarkers.size());
    if (o_.bias_weight > 0.0) {
      const std::vector<double> means = mean_errors(train_, states);
      for (std::size_t b = 0; b < means.size(); ++b) phi += o_.bias_weight * std::pow(omega(b) * means[b], 2);
    }
    for (std::size_t c : fit_chambers_) {
      double sum = 0.0;
      for (std::size_t s : teacher_forced_trajectories()) {
        for (double d : teacher_forced_error(model.chambers[c], set_.chambers[c], s, o_.warmup_beats, set_.model.dt)) sum += d * d;
      }
      phi += tf_scale(c) * sum;
    }
    return phi;
  }

 public:
  /// The closed-loop errors of the training samples at their limit cycles and their Jacobian in the
  /// weights (closed_loop_linearization).
  ClosedLoopLinearization linearize() {
    const std::size_t np = weights_.size(), nb = o_.biomarkers.size(), ns = train_.size(), nr = rows_per_sample();
    // Closed loop: per sample, the two-beat map's derivatives in the state and in every weight.
    const std::size_t nx = states_[train_.front()].state.size();
    std::vector<Eigen::MatrixXd> dPhi_dx(ns), dB_dx(ns), dPhi_dw(ns), dB_dw(ns);
    std::vector<Eigen::VectorXd> Phi0(ns), B0(ns);
    for (std::size_t i = 0; i < ns; ++i) {
      dPhi_dx[i].resize(nx, nx), dB_dx[i].resize(nr, nx), dPhi_dw[i].resize(nx, np), dB_dw[i].resize(nr, np);
    }
    // Two beats from x0, the second recorded. Its biomarkers are read at the sample where the base
    // run of the sample has its extreme (the envelope theorem: d(min V)/dw = ∂V(t*)/∂w), so that
    // every column of the differences takes the same branch. Off the limit cycle an extreme next
    // to the beat's boundary (ESV_LV at column E: the ejection ends at t = T) would otherwise switch
    // between the two ends of the beat, a kink that one-sided differences see.
    std::vector<std::vector<std::size_t>> at(ns);  // per sample and biomarker: the base's extreme sample
    auto two_beats = [&](const surrogate::Emulator& e, std::size_t i, const std::vector<double>& x0, Eigen::VectorXd& Phi,
                         Eigen::VectorXd& B, bool base) {
      surrogate::QueryOptions q;
      q.initial_state = x0;
      q.max_beats = 1;
      const auto r = e.query(set_.overrides[train_[i]], q);  // one beat, then the recorded one
      Phi = Eigen::Map<const Eigen::VectorXd>(r.final_state.data(), static_cast<Eigen::Index>(r.final_state.size()));
      B.resize(static_cast<Eigen::Index>(nb));
      if (base) at[i].assign(nb, 0);
      for (std::size_t b = 0; b < nb; ++b) {
        const Extreme x = extreme_of(o_.biomarkers[b]);
        if (!r.last_beat.has(x.column)) throw InputError("closed-loop fit: no column " + x.column + " in a query");
        const auto& v = r.last_beat.column(x.column);
        if (base) {
          at[i][b] = static_cast<std::size_t>((x.maximum ? std::max_element(v.begin(), v.end()) : std::min_element(v.begin(), v.end())) - v.begin());
        }
        B[static_cast<Eigen::Index>(b)] = v.at(at[i][b]);
      }
      std::vector<double> trace;  // fixed steps: no extreme to track
      append_trace(r.last_beat, trace);
      B.conservativeResize(static_cast<Eigen::Index>(nr));
      for (std::size_t j = 0; j < trace.size(); ++j) B[static_cast<Eigen::Index>(nb + j)] = trace[j];
    };
    // Base runs, then the columns of the states and of the weights (one emulator per weight).
    try {
      surrogate::for_each_with_emulator(set_.model, ns, o_.threads, [&](const surrogate::Emulator& e, std::size_t i) {
        two_beats(e, i, states_[train_[i]].state, Phi0[i], B0[i], true);
        return true;
      });
      surrogate::for_each_with_emulator(set_.model, ns * nx, o_.threads, [&](const surrogate::Emulator& e, std::size_t job) {
        const std::size_t i = job / nx, k = job % nx;
        std::vector<double> x0 = states_[train_[i]].state;
        const double h = o_.state_step * std::max(std::abs(x0[k]), 1e-3);
        x0[k] += h;
        Eigen::VectorXd Phi, B;
        two_beats(e, i, x0, Phi, B, false);
        dPhi_dx[i].col(static_cast<Eigen::Index>(k)) = (Phi - Phi0[i]) / h;
        dB_dx[i].col(static_cast<Eigen::Index>(k)) = (B - B0[i]) / h;
        return true;
      });
      parallel_for(
          np, o_.threads, [](int) {},
          [&](int, std::size_t p) {
            surrogate::EmulatorModel m = set_.model;
            weight(m, weights_[p]) += o_.weight_step;
            const surrogate::Emulator e(m);
            for (std::size_t i = 0; i < ns; ++i) {
              Eigen::VectorXd Phi, B;
              two_beats(e, i, states_[train_[i]].state, Phi, B, false);
              dPhi_dw[i].col(static_cast<Eigen::Index>(p)) = (Phi - Phi0[i]) / o_.weight_step;
              dB_dw[i].col(static_cast<Eigen::Index>(p)) = (B - B0[i]) / o_.weight_step;
            }
          });
    } catch (const SolverError& e) {
      throw SolverError(std::string("closed-loop fit: a two-beat run failed: ") + e.what());
    }
    ClosedLoopLinearization lin;
    lin.J.resize(static_cast<Eigen::Index>(ns * nr), static_cast<Eigen::Index>(np));
    lin.e.resize(static_cast<Eigen::Index>(ns * nr));
    for (std::size_t i = 0; i < ns; ++i) {
      const std::size_t s = train_[i];
      // (I − M) dx = ∂Φ₂/∂w with c·dx = 0, in least squares (c depends on the case only: kept).
      auto& c = volume_gradients_[s];
      if (c.empty()) c = volume_gradient(set_.model, set_.overrides[s], nx);
      Eigen::MatrixXd K(nx + 1, nx);
      K.topRows(nx) = Eigen::MatrixXd::Identity(nx, nx) - dPhi_dx[i];
      K.row(nx) = Eigen::Map<const Eigen::RowVectorXd>(c.data(), static_cast<Eigen::Index>(nx));
      Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nx + 1, np);
      rhs.topRows(nx) = dPhi_dw[i];
      const Eigen::MatrixXd dx_dw = K.colPivHouseholderQr().solve(rhs);
      const Eigen::MatrixXd dB = dB_dw[i] + dB_dx[i] * dx_dw;
      for (std::size_t r = 0; r < nr; ++r) {
        lin.J.row(static_cast<Eigen::Index>(i * nr + r)) = dB.row(static_cast<Eigen::Index>(r)) / fom_value(s, r);
        lin.e[static_cast<Eigen::Index>(i * nr + r)] = error(states_[s], s, r);
      }
    }
    return lin;
  }


 private:
  /// Gauss–Newton normal equations of Φ at the current weights: A = JᵀJ, g = JᵀR (R, J of the
  /// residual vector whose squared norm is Φ).
  void normal_equations(Eigen::MatrixXd& A, Eigen::VectorXd& g) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t np = weights_.size(), nb = o_.biomarkers.size(), ns = train_.size(), nr = rows_per_sample();
    const double re = 1.0 / std::sqrt(static_cast<double>(ns * nb));
    ClosedLoopLinearization lin = linearize();
    for (std::size_t i = 0; i < ns; ++i) {  // rows ω_b e_{s,b}, then √(τ/K) e of the trace points
      for (std::size_t r = 0; r < nr; ++r) {
        const auto row = static_cast<Eigen::Index>(i * nr + r);
        lin.J.row(row) *= row_weight(r);
        lin.e[row] *= row_weight(r);
      }
    }
    const Eigen::MatrixXd J = re * lin.J;
    const Eigen::VectorXd R = re * lin.e;
    A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(np), static_cast<Eigen::Index>(np));
    g = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(np));
    A.noalias() += J.transpose() * J;
    g.noalias() += J.transpose() * R;
    if (o_.bias_weight > 0.0) {  // rows √κ · mean_s e_{s,b}
      const double rb = std::sqrt(o_.bias_weight) / static_cast<double>(ns);
      Eigen::MatrixXd Jb = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(nb), static_cast<Eigen::Index>(np));
      Eigen::VectorXd Rb = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(nb));
      for (std::size_t i = 0; i < ns; ++i) {
        Jb += rb * lin.J.middleRows(static_cast<Eigen::Index>(i * nr), static_cast<Eigen::Index>(nb));
        Rb += rb * lin.e.segment(static_cast<Eigen::Index>(i * nr), static_cast<Eigen::Index>(nb));
      }
      A.noalias() += Jb.transpose() * Jb;
      g.noalias() += Jb.transpose() * Rb;
    }
    // Teacher-forced P̄ errors of each fitted chamber: columns of its own weights.
    for (std::size_t c : fit_chambers_) {
      std::vector<std::size_t> cols;
      for (std::size_t p = 0; p < np; ++p) {
        if (weights_[p].chamber == c) cols.push_back(p);
      }
      const double rt = std::sqrt(tf_scale(c));
      const int steps = set_.chambers[c].steps;
      const std::vector<std::size_t> teacher = teacher_forced_trajectories();
      const std::size_t nt = teacher.size();
      std::vector<Eigen::MatrixXd> Jc(nt, Eigen::MatrixXd(steps, static_cast<Eigen::Index>(cols.size())));
      std::vector<Eigen::VectorXd> Rc(nt);
      parallel_for(
          cols.size() + 1, o_.threads, [](int) {},
          [&](int, std::size_t k) {
            surrogate::ChamberNet net = set_.model.chambers[c];
            if (k < cols.size()) weight(net, weights_[cols[k]]) += o_.weight_step;
            for (std::size_t i = 0; i < nt; ++i) {
              const auto d = teacher_forced_error(net, set_.chambers[c], teacher[i], o_.warmup_beats, set_.model.dt);
              const Eigen::Map<const Eigen::VectorXd> dv(d.data(), steps);
              if (k < cols.size()) {
                Jc[i].col(static_cast<Eigen::Index>(k)) = rt * dv / o_.weight_step;
              } else {
                Rc[i] = rt * dv;
              }
            }
          });
      for (std::size_t i = 0; i < nt; ++i) {
        for (Eigen::Index k = 0; k < Jc[i].cols(); ++k) Jc[i].col(k) -= Rc[i] / o_.weight_step;
        const Eigen::MatrixXd JtJ = Jc[i].transpose() * Jc[i];
        const Eigen::VectorXd JtR = Jc[i].transpose() * Rc[i];
        for (std::size_t a = 0; a < cols.size(); ++a) {
          g[cols[a]] += JtR[a];
          for (std::size_t b = 0; b < cols.size(); ++b) A(cols[a], cols[b]) += JtJ(a, b);
        }
      }
    }
    progress_ << "train: closed-loop fit: Jacobian of " << ns << " samples x " << np << " weights in "
              << format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) << " s\n"
              << std::flush;
  }

  void say(const std::string& when, double phi, const std::vector<double>& train, const std::vector<double>& validation) {
    progress_ << "train: closed-loop fit " << when << ": objective " << format_number(phi) << "; max rel. training";
    for (std::size_t b = 0; b < train.size(); ++b) progress_ << " " << o_.biomarkers[b] << " " << format_number(100.0 * train[b]) << "%";
    const std::vector<double> rms = trace_rms(train_, states_);
    for (std::size_t ci = 0; ci < rms.size(); ++ci) {
      progress_ << " V_" << set_.model.chambers[fit_chambers_[ci]].name << " trace RMS " << format_number(100.0 * rms[ci]) << "%";
    }
    if (validation_.empty()) {
      progress_ << "\n" << std::flush;
      return;
    }
    progress_ << "; validation";
    for (std::size_t b = 0; b < validation.size(); ++b) {
      progress_ << " " << o_.biomarkers[b] << " " << format_number(100.0 * validation[b]) << "%";
    }
    progress_ << "\n" << std::flush;
  }

  TrainingSet& set_;
  const ClosedLoopFitOptions& o_;
  std::ostream& progress_;
  std::vector<std::size_t> fit_chambers_;
  std::vector<Weight> weights_;
  std::vector<std::size_t> train_, validation_;
  std::vector<std::size_t> added_;  ///< added trajectories of the training split (teacher-forced term only)
  std::vector<CycleState> states_;  ///< per set sample
  std::map<std::size_t, std::vector<double>> volume_gradients_;  ///< per set sample (volume_gradient)
  std::vector<std::size_t> trace_steps_;  ///< steps of the beat with a trace point (empty: no trace rows)
};

}  // namespace

ClosedLoopLinearization closed_loop_linearization(TrainingSet& set, const ClosedLoopFitOptions& options, std::ostream& progress) {
  ClosedLoopFit fit(set, options, progress);
  fit.start_cycles();
  return fit.linearize();
}

ClosedLoopFitReport closed_loop_fit(TrainingSet& set, const ClosedLoopFitOptions& options, std::ostream& progress) {
  ClosedLoopFit fit(set, options, progress);
  return fit.run();
}

}  // namespace heartemu::training
