#include "nn/affine_fold.h"

#include <gtest/gtest.h>

#include "core/rng.h"
#include "unit/status_of.h"

namespace lfd::nn {
namespace {

Mlp make_net(bool layer_norm, Activation out_act = Activation::kIdentity) {
  MlpSpec s;
  s.input_dim = 3;
  s.hidden = {16, 8};
  s.output_dim = 2;
  s.activation = Activation::kRelu;
  s.output_activation = out_act;
  s.layer_norm = layer_norm;
  Rng rng(4);
  return Mlp(s, rng);
}

TEST(AffineFoldTest, FoldedNetworkComputesTheMapsAroundTheOriginal) {
  for (bool ln : {false, true}) {
    const Mlp net = make_net(ln);
    Vector is(3), it(3), os(2), ot(2);
    is << 2.0f, 0.5f, -3.0f;
    it << 0.1f, -1.0f, 4.0f;
    os << 10.0f, 0.01f;
    ot << -5.0f, 0.25f;
    const Mlp folded = fold_affine(net, is, it, os, ot);
    Rng rng(7);
    Matrix x(3, 20), y, yf;
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = static_cast<float>(rng.normal());
    Matrix xt = (is.asDiagonal() * x).colwise() + it;
    net.infer_batch(xt, y);
    y = (os.asDiagonal() * y).colwise() + ot;
    folded.infer_batch(x, yf);
    EXPECT_LT((y - yf).cwiseAbs().maxCoeff(), 1e-4f * (1.0f + y.cwiseAbs().maxCoeff()))
        << "layer_norm " << ln;
  }
}

TEST(AffineFoldTest, EmptyMapsKeepTheNetworkAndBadShapesAreRefused) {
  const Mlp net = make_net(true);
  const Mlp same = fold_affine(net, Vector(), Vector(), Vector(), Vector());
  EXPECT_EQ(same.params(), net.params());
  EXPECT_EQ(lfd::testing::code_of([&] { fold_affine(net, Vector(2), Vector(2), Vector(), Vector()); }),
            LFD_E_DIMENSION);
  EXPECT_EQ(lfd::testing::code_of([&] {
              fold_affine(make_net(false, Activation::kTanh), Vector(), Vector(),
                          Vector::Ones(2), Vector::Zero(2));
            }),
            LFD_E_INVALID_ARGUMENT);
}

}  // namespace
}  // namespace lfd::nn
