// The libtorch part of `heartemu train` (train.hpp): rollout of the latent ODE through time and its
// fit by Adam then L-BFGS. The only training translation unit that includes torch headers; built
// into the torch module (surrogate/torch_plugin.hpp), entry point heartemu_torch_fit_chambers.
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>

#include "core/errors.hpp"
#include "core/parallel_for.hpp"
#include "core/text_format.hpp"
#include "training/train/permissivity_sensitivity.hpp"
#include "training/train/train.hpp"

namespace heartemu::training {

namespace {

using torch::Tensor;

struct Net {
  std::vector<Tensor> W, b;  ///< hidden layers (tanh) then the output layer
  int latent = 0;
  std::vector<Tensor> parameters() const {
    std::vector<Tensor> p;
    for (std::size_t l = 0; l < W.size(); ++l) p.push_back(W[l]), p.push_back(b[l]);
    return p;
  }
  Net clone() const {
    Net n;
    n.latent = latent;
    for (const auto& t : W) n.W.push_back(t.detach().clone().set_requires_grad(true));
    for (const auto& t : b) n.b.push_back(t.detach().clone().set_requires_grad(true));
    return n;
  }
};

const auto kF64 = torch::TensorOptions().dtype(torch::kFloat64);

Net init_net(int latent, int features, int hidden, int hidden_layers) {
  Net n;
  n.latent = latent;
  int cols = latent + features;
  for (int l = 0; l <= hidden_layers; ++l) {
    const int rows = l < hidden_layers ? hidden : 2 * latent;  // output: gate targets, rates
    const double a = std::sqrt(6.0 / (rows + cols)) * (l < hidden_layers ? 1.0 : 0.5);
    n.W.push_back((torch::rand({rows, cols}, kF64) * 2.0 - 1.0).mul(a).set_requires_grad(true));
    n.b.push_back(torch::zeros({rows}, kF64).set_requires_grad(true));
    cols = rows;
  }
  return n;
}

/// The weights of a trained chamber as a Net (a closed-loop round continues from them).
Net import_net(const surrogate::ChamberNet& net) {
  Net n;
  n.latent = net.latent;
  for (const auto& L : net.layers) {
    n.W.push_back(torch::from_blob(const_cast<double*>(L.W.data()), {L.rows, L.cols}, kF64).clone().set_requires_grad(true));
    n.b.push_back(torch::from_blob(const_cast<double*>(L.b.data()), {L.rows}, kF64).clone().set_requires_grad(true));
  }
  return n;
}

/// The gated update of surrogate/latent_chamber.cpp: z + (1 − exp(−k dt))(σ(o_a) − z), k = softplus(o_k)/τ.
Tensor step(const Net& n, const Tensor& z, const Tensor& pre_k, const Tensor& Wz, double dt, double tau) {
  Tensor a = torch::tanh(torch::addmm(pre_k, z, Wz.t()));
  for (std::size_t l = 1; l + 1 < n.W.size(); ++l) a = torch::tanh(torch::addmm(n.b[l], a, n.W[l].t()));
  const Tensor o = torch::addmm(n.b.back(), a, n.W.back().t());
  const Tensor target = torch::sigmoid(o.slice(1, 0, n.latent));
  const Tensor rate = torch::softplus(o.slice(1, n.latent)) / tau;
  return z - torch::expm1(-rate * dt) * (target - z);
}

/// Predicted permissivity P̄ = z_0 [steps, batch] over the last of warmup + 1 beats.
Tensor rollout(const Net& n, const Tensor& ext, int warmup, double dt, double tau) {
  const int64_t steps = ext.size(0), batch = ext.size(1), m = n.latent;
  const Tensor Wz = n.W[0].slice(1, 0, m);
  const Tensor We = n.W[0].slice(1, m);
  const Tensor pre = torch::matmul(ext, We.t()) + n.b[0];  // [steps, batch, hidden]
  Tensor z = torch::zeros({batch, m}, kF64);
  {
    torch::NoGradGuard no_grad;
    const Tensor pre_d = pre.detach();
    const Tensor Wz_d = Wz.detach();
    for (int w = 0; w < warmup; ++w) {
      for (int64_t k = 0; k < steps; ++k) z = step(n, z, pre_d[k], Wz_d, dt, tau);
    }
  }
  std::vector<Tensor> zs;
  zs.reserve(steps);
  for (int64_t k = 0; k < steps; ++k) {
    zs.push_back(z);
    z = step(n, z, pre[k], Wz, dt, tau);
  }
  return torch::stack(zs).select(2, 0);
}

/// P̄ [steps, batch] of a batch: the mean over each sample's latent instances (segment_states).
Tensor permissivity(const Net& n, const Tensor& ext, int64_t instances, int warmup, double dt, double tau) {
  const Tensor P = rollout(n, ext, warmup, dt, tau);
  if (instances == 1) return P;
  return P.view({P.size(0), P.size(1) / instances, instances}).mean(2);
}

void export_net(const Net& n, surrogate::ChamberNet& net) {
  net.layers.clear();
  for (std::size_t l = 0; l < n.W.size(); ++l) {
    surrogate::DenseLayer L;
    const Tensor W = n.W[l].detach().contiguous();
    const Tensor b = n.b[l].detach().contiguous();
    L.rows = static_cast<int>(W.size(0));
    L.cols = static_cast<int>(W.size(1));
    L.W.assign(W.data_ptr<double>(), W.data_ptr<double>() + W.numel());
    L.b.assign(b.data_ptr<double>(), b.data_ptr<double>() + b.numel());
    net.layers.push_back(std::move(L));
  }
}

/// One split's samples: exogenous inputs [steps, batch, features], target P̄ [steps, batch], and for the
/// biomarker term (TrainSpec::biomarker_weight) the sensitivities G [batch, biomarkers, windows] with
/// the window-mean matrix A [windows, steps], the offsets O [batch, biomarkers] and the number of
/// samples that have them.
struct Batch {
  Tensor ext, target, G, A, O;  ///< ext [steps, batch · instances, features]
  int64_t instances = 1;        ///< latent states per sample (ChamberTrajectories::instances)
  double with_sensitivity = 0.0;
  bool defined() const { return ext.defined(); }
};

Batch gather(const ChamberTrajectories& tr, const std::vector<int>& split, int which) {
  Batch b;
  std::vector<int64_t> idx;
  for (std::size_t s = 0; s < split.size(); ++s) {
    if (split[s] == which) idx.push_back(static_cast<int64_t>(s));
  }
  if (idx.empty()) return b;
  const int64_t n = static_cast<int64_t>(split.size());
  b.instances = tr.instances;
  const Tensor all_ext =
      torch::from_blob(const_cast<double*>(tr.exogenous.data()), {n, tr.steps, b.instances, tr.features}, kF64);
  const Tensor all_t = torch::from_blob(const_cast<double*>(tr.target.data()), {n, tr.steps}, kF64);
  const Tensor sel = torch::tensor(idx, torch::kLong);
  b.ext = all_ext.index_select(0, sel)
              .permute({1, 0, 2, 3})
              .reshape({tr.steps, static_cast<int64_t>(idx.size()) * b.instances, tr.features})
              .contiguous();
  b.target = all_t.index_select(0, sel).t().contiguous();
  if (tr.sensitivity.empty()) return b;
  const int64_t nb = tr.sensitivity_biomarkers, J = tr.sensitivity_windows;
  std::vector<double> g(idx.size() * nb * J, 0.0);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const std::size_t from = static_cast<std::size_t>(idx[i] * nb * J);
    if (from >= tr.sensitivity.size()) continue;  // added after the sensitivities (closed-loop rounds)
    bool any = false;
    for (int64_t k = 0; k < nb * J; ++k) any |= (g[i * nb * J + k] = tr.sensitivity[from + k]) != 0.0;
    b.with_sensitivity += any ? 1.0 : 0.0;
  }
  if (b.with_sensitivity == 0.0) return b;
  b.G = torch::from_blob(g.data(), {static_cast<int64_t>(idx.size()), nb, J}, kF64).clone();
  std::vector<double> offset(idx.size() * nb, 0.0);
  for (std::size_t i = 0; i < idx.size(); ++i) {
    const std::size_t from = static_cast<std::size_t>(idx[i] * nb);
    if (from + nb > tr.sensitivity_offset.size()) continue;
    std::copy(tr.sensitivity_offset.begin() + from, tr.sensitivity_offset.begin() + from + nb, offset.begin() + i * nb);
  }
  b.O = torch::from_blob(offset.data(), {static_cast<int64_t>(idx.size()), nb}, kF64).clone();
  std::vector<double> a(J * tr.steps, 0.0), count(J, 0.0);
  for (int k = 0; k < tr.steps; ++k) count[sensitivity_window(k, tr.steps, static_cast<int>(J))] += 1.0;
  for (int k = 0; k < tr.steps; ++k) {
    const int j = sensitivity_window(k, tr.steps, static_cast<int>(J));
    a[j * tr.steps + k] = 1.0 / count[j];
  }
  b.A = torch::from_blob(a.data(), {J, tr.steps}, kF64).clone();
  return b;
}

/// Resumable state of one chamber's fit (TrainingSet::resume_dir): the weights, the best weights so
/// far and the scalars of the loop (with Adam's moments, saved beside them), so that the continued fit
/// is the uninterrupted one. A finished fit's record holds its best weights only.
struct FitState {
  Net n, best;
  int iteration = 0;  ///< Adam iterations done
  double best_validation = 0.0, train_loss = 0.0, rms = 0.0;
  int since_best = 0;
};

void write_net(torch::serialize::OutputArchive& a, const std::string& prefix, const Net& n) {
  for (std::size_t l = 0; l < n.W.size(); ++l) {
    a.write(prefix + "W" + std::to_string(l), n.W[l].detach());
    a.write(prefix + "b" + std::to_string(l), n.b[l].detach());
  }
}

Net read_net(torch::serialize::InputArchive& a, const std::string& prefix, const Net& shape) {
  Net n;
  n.latent = shape.latent;
  for (std::size_t l = 0; l < shape.W.size(); ++l) {
    Tensor W, b;
    a.read(prefix + "W" + std::to_string(l), W);
    a.read(prefix + "b" + std::to_string(l), b);
    if (!W.sizes().equals(shape.W[l].sizes()) || !b.sizes().equals(shape.b[l].sizes())) {
      throw InputError("train --resume: a saved chamber state has other layer shapes than this spec");
    }
    n.W.push_back(W.clone().set_requires_grad(true));
    n.b.push_back(b.clone().set_requires_grad(true));
  }
  return n;
}

/// Writes the state to path atomically (a crash leaves the previous file): with Adam's moments for an
/// unfinished fit, without them (and without the current weights) for a finished one.
void save_fit_state(const std::string& path, const FitState& f, const torch::optim::Adam* adam) {
  torch::serialize::OutputArchive a;
  write_net(a, "best.", f.best);
  const std::pair<const char*, double> scalars[] = {{"iteration", f.iteration},       {"best_validation", f.best_validation},
                                                    {"train_loss", f.train_loss},     {"rms", f.rms},
                                                    {"since_best", f.since_best}};
  for (const auto& [key, v] : scalars) a.write(key, torch::tensor(v, kF64));
  if (adam) {
    write_net(a, "n.", f.n);
    torch::serialize::OutputArchive o;
    adam->save(o);
    a.write("adam", o);
  }
  const std::string tmp = path + ".tmp";
  a.save_to(tmp);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error("cannot write " + path);
}

/// Reads what save_fit_state wrote into archive a (opened by the caller, so that an unfinished fit's
/// Adam moments can be loaded from it onto the restored weights); `unfinished`: with the current weights.
FitState read_fit_state(torch::serialize::InputArchive& a, const Net& shape, bool unfinished) {
  FitState f;
  f.best = read_net(a, "best.", shape);
  if (unfinished) f.n = read_net(a, "n.", shape);
  auto scalar = [&](const char* key) {
    Tensor t;
    a.read(key, t);
    return t.item<double>();
  };
  f.iteration = static_cast<int>(scalar("iteration"));
  f.best_validation = scalar("best_validation");
  f.train_loss = scalar("train_loss");
  f.rms = scalar("rms");
  f.since_best = static_cast<int>(scalar("since_best"));
  return f;
}

}  // namespace

TrainReport fit_chambers_torch(const TrainSpec& spec, TrainingSet& set, std::ostream& progress,
                               const std::string& checkpoint_path, bool sensitivity_chambers_only) {
  const auto start = std::chrono::steady_clock::now();
  torch::set_num_threads(1);
  TrainReport report;
  std::mutex mutex;
  const std::size_t nc = set.model.chambers.size();
  // Initial weights drawn in chamber order before any fit starts, so the result does not depend on
  // how the chambers are scheduled over threads; a chamber that has weights continues from them.
  std::vector<Net> nets;
  for (std::size_t c = 0; c < nc; ++c) {
    torch::manual_seed(spec.seed * 1000003ULL + c);
    const surrogate::ChamberNet& net = set.model.chambers[c];
    const auto own = spec.chambers.find(net.name);
    const int hidden = own != spec.chambers.end() && own->second.hidden > 0 ? own->second.hidden : spec.hidden;
    nets.push_back(net.layers.empty() ? init_net(net.latent, set.chambers[c].features, hidden, spec.hidden_layers)
                                      : import_net(net));
  }
  auto say = [&](const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex);
    progress << line << std::flush;
  };
  auto fit_one = [&](std::size_t c) {
    surrogate::ChamberNet& net = set.model.chambers[c];
    const ChamberTrajectories& tr = set.chambers[c];
    if (sensitivity_chambers_only && tr.sensitivity.empty()) return;
    const Batch train = gather(tr, set.split, 0);
    const Batch validation = gather(tr, set.split, 1);
    const bool has_val = validation.defined();
    const double dt = set.model.dt, tau = net.time_scale;
    Net n = nets[c];
    // TrainingSet::resume_dir: this fit's state files (stage = the fit_chambers call, 1-based).
    const std::string state_path = set.resume_dir.empty() ? std::string()
        : set.resume_dir + "/stage" + std::to_string(set.fit_stage) + "_" + net.name + ".state.pt";
    const std::string done_path = set.resume_dir.empty() ? std::string()
        : set.resume_dir + "/stage" + std::to_string(set.fit_stage) + "_" + net.name + ".done.pt";
    if (spec.resume && !done_path.empty() && std::filesystem::exists(done_path)) {  // this fit had ended: as it ended
      torch::serialize::InputArchive archive;
      archive.load_from(done_path);
      const FitState f = read_fit_state(archive, n, false);
      std::lock_guard<std::mutex> lock(mutex);
      export_net(f.best, net);
      report.final_loss[net.name + ".train"] = f.train_loss;
      report.final_loss[net.name + ".validation"] = f.best_validation;
      progress << "train " << net.name << ": done (resumed: fit " << set.fit_stage << " as it ended), loss "
               << format_number(f.train_loss) << " validation " << format_number(f.best_validation)
               << " (validation RMS of P̄ " << format_number(f.rms) << ")\n" << std::flush;
      return;
    }
    // Squared error of P̄, optionally relative: (P̂ − P)/(P + floor) weighs the relaxed phases, where a
    // small absolute error is a large share of the wall stress (TrainSpec::relative_floor); plus the
    // biomarker term (TrainSpec::biomarker_weight): the closed-loop relative biomarker errors the P̄
    // error predicts through the sensitivities, r = O + G · (A δ) (O: TrainSpec::biomarker_rounds).
    auto loss_of = [&](const Net& nn, const Batch& b) {
      const Tensor d = permissivity(nn, b.ext, b.instances, spec.warmup_beats, dt, tau) - b.target;
      Tensor loss = spec.relative_floor <= 0.0
                        ? torch::mean(torch::square(d))
                        : torch::mean(torch::square(d / (b.target.abs() + spec.relative_floor))) *
                              (spec.relative_floor * spec.relative_floor);
      if (spec.biomarker_weight > 0.0 && b.G.defined()) {
        const Tensor r = b.O + torch::einsum("bkj,jb->bk", {b.G, torch::matmul(b.A, d)});
        loss = loss + spec.biomarker_weight * torch::sum(torch::square(r)) / (b.with_sensitivity * b.G.size(1));
        if (spec.biomarker_diagonal > 0.0) {  // Σ_j g² mean_{t∈j} δ²: no cancellation between windows
          const Tensor q = torch::einsum("bkj,jb->bk", {torch::square(b.G), torch::matmul(b.A, torch::square(d))});
          loss = loss + spec.biomarker_diagonal * torch::sum(q) / (b.with_sensitivity * b.G.size(1));
        }
      }
      return loss;
    };
    auto val_loss = [&](const Net& nn) {
      torch::NoGradGuard g;
      return loss_of(nn, has_val ? validation : train).item<double>();
    };
    int first = 1;  // the first Adam iteration to run
    FitState resumed;
    torch::serialize::InputArchive archive;
    const bool resuming = spec.resume && !state_path.empty() && std::filesystem::exists(state_path);
    if (resuming) {  // an unfinished fit: its weights first, then Adam on them with its saved moments
      archive.load_from(state_path);
      resumed = read_fit_state(archive, n, true);
      n = resumed.n;
      first = resumed.iteration + 1;
    }
    Net best = resuming ? resumed.best : n.clone();
    double best_val = resuming ? resumed.best_validation : val_loss(n);
    int since_best = resuming ? resumed.since_best : 0;
    double train_loss = resuming ? resumed.train_loss : 0.0;
    torch::optim::Adam adam(n.parameters(), torch::optim::AdamOptions(spec.learning_rate));
    if (resuming) {  // Adam's moments, onto the parameters it was built on (the restored ones)
      torch::serialize::InputArchive moments;
      archive.read("adam", moments);
      adam.load(moments);
      say("train " + net.name + ": resumed fit " + std::to_string(set.fit_stage) + " at adam iteration " +
          std::to_string(resumed.iteration) + "/" + std::to_string(spec.adam_iterations) + "\n");
    }
    int stopped_after = 0;  // > 0: the Adam iteration after which the time limit stopped the fit
    for (int it = first; it <= spec.adam_iterations; ++it) {
      if (spec.learning_rate_decay != 1.0) {  // TrainSpec::learning_rate_decay: exponential from learning_rate
        const double lr = spec.learning_rate * std::pow(spec.learning_rate_decay, (it - 1.0) / std::max(1, spec.adam_iterations - 1));
        for (auto& group : adam.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
      }
      adam.zero_grad();
      Tensor loss = loss_of(n, train);
      loss.backward();
      adam.step();
      train_loss = loss.item<double>();
      if (!std::isfinite(train_loss)) break;
      if (it % 5 == 0 || it == spec.adam_iterations) {
        const double v = val_loss(n);
        if (v < best_val) {
          best_val = v;
          best = n.clone();
          since_best = 0;
        } else {
          since_best += 5;
        }
        if (it % 25 == 0) {
          say("train " + net.name + ": adam " + std::to_string(it) + "/" + std::to_string(spec.adam_iterations) + " loss " +
              format_number(train_loss) + " validation " + format_number(v) + "\n");
        }
        if (since_best >= spec.patience) {
          say("train " + net.name + ": early stop at adam iteration " + std::to_string(it) + "\n");
          break;
        }
      }
      if (spec.checkpoint_every > 0 && it % spec.checkpoint_every == 0 && !checkpoint_path.empty()) {
        std::lock_guard<std::mutex> lock(mutex);
        export_net(best, net);
        surrogate::save_model(checkpoint_path, set.model);
      }
      if (spec.checkpoint_every > 0 && it % spec.checkpoint_every == 0 && !state_path.empty()) {
        FitState f;
        f.n = n, f.best = best, f.iteration = it, f.best_validation = best_val, f.since_best = since_best,
        f.train_loss = train_loss;
        save_fit_state(state_path, f, &adam);
        if (spec.past_time_limit() && it < spec.adam_iterations) {
          stopped_after = it;
          break;
        }
      }
    }
    if (stopped_after > 0) {
      std::lock_guard<std::mutex> lock(mutex);
      set.stopped = true;
      progress << "train " << net.name << ": stopped at the time limit after adam iteration " << stopped_after << "/"
               << spec.adam_iterations << " (state in " << state_path << ")\n" << std::flush;
      return;
    }
    n = best.clone();
    if (spec.lbfgs_iterations > 0) {
      torch::optim::LBFGS lbfgs(n.parameters(), torch::optim::LBFGSOptions(1.0)
                                                     .max_iter(spec.lbfgs_iterations)
                                                     .history_size(20)
                                                     .line_search_fn("strong_wolfe"));
      auto closure = [&]() {
        lbfgs.zero_grad();
        Tensor loss = loss_of(n, train);
        loss.backward();
        return loss;
      };
      double before = 0.0, after = 0.0;
      {
        torch::NoGradGuard g;
        before = loss_of(n, train).item<double>();
      }
      lbfgs.step(closure);
      const double v = val_loss(n);
      {
        torch::NoGradGuard g;
        after = loss_of(n, train).item<double>();
      }
      say("train " + net.name + ": l-bfgs loss " + format_number(before) + " -> " + format_number(after) + ", validation " +
          format_number(v) + " (adam best " + format_number(best_val) + ")\n");
      if (std::isfinite(v) && v < best_val) {
        best_val = v;
        best = n.clone();
      }
    }
    {
      torch::NoGradGuard g;
      train_loss = loss_of(best, train).item<double>();
    }
    std::lock_guard<std::mutex> lock(mutex);
    export_net(best, net);
    report.final_loss[net.name + ".train"] = train_loss;
    report.final_loss[net.name + ".validation"] = best_val;
    double rms = std::sqrt(best_val);
    if (spec.biomarker_weight > 0.0 && train.G.defined()) {  // the loss holds the biomarker term: P̄ alone
      torch::NoGradGuard g;
      const Batch& b = has_val ? validation : train;
      rms = std::sqrt(torch::mean(torch::square(permissivity(best, b.ext, b.instances, spec.warmup_beats, dt, tau) - b.target))
                          .item<double>());
    }
    if (!done_path.empty()) {
      FitState f;
      f.best = best, f.iteration = spec.adam_iterations, f.best_validation = best_val, f.train_loss = train_loss, f.rms = rms;
      save_fit_state(done_path, f, nullptr);
    }
    progress << "train " << net.name << ": done, loss " << format_number(train_loss) << " validation "
             << format_number(best_val) << " (validation RMS of P̄ " << format_number(rms) << "; largest training P "
             << format_number(net.permissivity_scale) << ")\n" << std::flush;
  };
  // parallel_for hands out the next chamber not yet started (not a fixed round-robin share: with 2
  // threads the LV and RV, the slow fits, would both fall to the second one) and rethrows a fit's
  // exception (e.g. a resume state of other shapes). The result does not depend on the schedule: the
  // initial weights were drawn above and the fits are independent.
  parallel_for(nc, std::min<int>(spec.threads, static_cast<int>(nc)), [](int) {},
               [&](int, std::size_t c) { fit_one(c); });
  report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace heartemu::training

/// fit_chambers (train.hpp) for the main program, which does not link libtorch; exceptions cross
/// the call (one compiler, one C++ runtime).
extern "C" void heartemu_torch_fit_chambers(const heartemu::training::TrainSpec* spec, heartemu::training::TrainingSet* set,
                                            std::ostream* progress, const std::string* checkpoint_path,
                                            bool sensitivity_chambers_only, heartemu::training::TrainReport* report) {
  *report = heartemu::training::fit_chambers_torch(*spec, *set, *progress, *checkpoint_path, sensitivity_chambers_only);
}
