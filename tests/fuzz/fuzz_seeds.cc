// Writes the seed corpora of the fuzz targets into DIR/{dataset,policy,
// checkpoint}: the golden files, small generated files of each kind, and the
// bare FlatBuffer payload of each (for the sealed-payload half of the targets).
//   lfd_fuzz_seeds DIR GOLDEN_DATA_DIR
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/atomic_file.h"
#include "data/checkpoint_io.h"
#include "data/dataset_io.h"
#include "data/envelope.h"
#include "data/policy_io.h"

namespace {

void put(const std::string& dir, const std::string& name, const std::vector<uint8_t>& img) {
  lfd::write_file_atomic(dir + "/" + name, img.data(), img.size());
  const std::vector<uint8_t> payload(img.begin() + lfd::kEnvelopeHeaderBytes, img.end());
  lfd::write_file_atomic(dir + "/" + name + ".payload", payload.data(), payload.size());
}

lfd::LayerData layer(uint32_t in, uint32_t out, lfd::Activation a, bool ln) {
  lfd::LayerData l;
  l.in = in;
  l.out = out;
  l.activation = a;
  l.layer_norm = ln;
  l.weight.assign(static_cast<size_t>(in) * out, 0.25f);
  l.bias.assign(out, -0.5f);
  if (ln) {
    l.ln_gain.assign(out, 1.0f);
    l.ln_bias.assign(out, 0.0f);
  }
  return l;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s OUT_DIR GOLDEN_DATA_DIR\n", argv[0]);
    return 2;
  }
  const std::string out = argv[1], golden = argv[2];
  try {
    put(out + "/dataset", "golden_v1.lfdd", lfd::read_file(golden + "/golden_v1.lfdd"));
    put(out + "/policy", "golden_v1.lfdp", lfd::read_file(golden + "/golden_v1.lfdp"));

    lfd::Dataset ds(2, lfd::ActionSpace::discrete(3));
    ds.fields().push_back({"x", 0, 1});
    ds.metadata()["task"] = "seed";
    ds.begin_episode(1);
    const float obs[2] = {0.5f, -1.0f}, act[1] = {2.0f};
    ds.add_step(obs, act, 1.0f);
    ds.add_step(obs, act, -1.0f);
    ds.end_episode(obs, LFD_END_TRUNCATED);
    put(out + "/dataset", "discrete.lfdd", lfd::serialize_dataset(ds));

    lfd::PolicySnapshot p;
    p.algorithm = "bc";
    p.obs_dim = 2;
    p.act_space = lfd::ActionSpace::discrete(3);
    p.networks.push_back({"pi",
                          {layer(2, 3, lfd::Activation::kRelu, true),
                           layer(3, 3, lfd::Activation::kIdentity, false)}});
    p.head = lfd::HeadKind::kCategorical;
    p.act_kind = LFD_ACT_ARGMAX;
    put(out + "/policy", "categorical.lfdp", lfd::serialize_policy(p));

    lfd::LearnerState s;
    s.algorithm = "bc";
    s.config["lr"] = "0.001";
    s.networks = p.networks;
    s.floats["adam.m"] = {0.0f, 1.0f, INFINITY};
    s.doubles["best"] = {1.5};
    s.u64s["rng"] = {1, 2, 3, 4};
    s.strings["phase"] = "offline";
    s.datasets.push_back(ds);
    put(out + "/checkpoint", "small.lfdc", lfd::serialize_checkpoint(s));
  } catch (const lfd::Error& e) {
    std::fprintf(stderr, "lfd_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
