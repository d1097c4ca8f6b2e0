// The libtorch inference path of the latent rate N(u) (emulator_model.hpp). The only translation
// unit of the query path that includes torch headers: it compiles slowly, and it is built into the
// torch module (torch_plugin.hpp), entry point heartemu_torch_latent_rate.
#include <torch/torch.h>

#include "surrogate/emulator_run.hpp"

namespace heartemu::surrogate {
namespace {

class TorchLatentRate final : public LatentRate {
 public:
  explicit TorchLatentRate(const ChamberNet& net) : in_(net.input_size()), out_(2 * net.latent) {
    const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
    for (const auto& L : net.layers) {
      W_.push_back(torch::from_blob(const_cast<double*>(L.W.data()), {L.rows, L.cols}, opts).clone());
      b_.push_back(torch::from_blob(const_cast<double*>(L.b.data()), {L.rows}, opts).clone());
    }
  }
  void evaluate(const double* u, double* dz) const override {
    torch::NoGradGuard no_grad;
    torch::Tensor x = torch::from_blob(const_cast<double*>(u), {in_}, torch::TensorOptions().dtype(torch::kFloat64));
    for (std::size_t l = 0; l < W_.size(); ++l) {
      x = torch::addmv(b_[l], W_[l], x);
      if (l + 1 < W_.size()) x = torch::tanh(x);
    }
    const double* y = x.contiguous().data_ptr<double>();
    std::copy(y, y + out_, dz);
  }

 private:
  int64_t in_, out_;
  std::vector<torch::Tensor> W_, b_;
};

}  // namespace
}  // namespace heartemu::surrogate

/// A new TorchLatentRate of *net (the caller owns it; deleted through LatentRate's virtual destructor).
extern "C" heartemu::surrogate::LatentRate* heartemu_torch_latent_rate(const heartemu::surrogate::ChamberNet* net) {
  return new heartemu::surrogate::TorchLatentRate(*net);
}
