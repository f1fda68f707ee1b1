#include "nn/network_data.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.h"

namespace lfd {
namespace {

NetworkData two_layers() {
  NetworkData d;
  d.name = "pi";
  LayerData a;
  a.in = 3;
  a.out = 2;
  a.activation = Activation::kTanh;
  a.layer_norm = true;
  a.weight.assign(6, 0.1f);
  a.bias.assign(2, 0.0f);
  a.ln_gain.assign(2, 1.0f);
  a.ln_bias.assign(2, 0.0f);
  LayerData b;
  b.in = 2;
  b.out = 1;
  b.weight.assign(2, 0.5f);
  b.bias.assign(1, 0.0f);
  d.layers = {a, b};
  return d;
}

lfd_status code_of(const NetworkData& d) {
  try {
    d.validate("test");
  } catch (const Error& e) {
    return e.code();
  }
  return LFD_OK;
}

TEST(NetworkData, CountsAndValidates) {
  NetworkData d = two_layers();
  EXPECT_EQ(d.input_dim(), 3u);
  EXPECT_EQ(d.output_dim(), 1u);
  EXPECT_EQ(d.num_parameters(), 6u + 2 + 4 + 2 + 1);
  EXPECT_EQ(code_of(d), LFD_OK);
  NetworkData chain = two_layers();
  chain.layers[1].in = 3;
  EXPECT_EQ(code_of(chain), LFD_E_FORMAT);
  NetworkData nan = two_layers();
  nan.layers[0].weight[2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(code_of(nan), LFD_E_FORMAT);
  NetworkData ln = two_layers();
  ln.layers[0].ln_gain.pop_back();
  EXPECT_EQ(code_of(ln), LFD_E_FORMAT);
  EXPECT_EQ(code_of(NetworkData{}), LFD_E_FORMAT);
}

}  // namespace
}  // namespace lfd
