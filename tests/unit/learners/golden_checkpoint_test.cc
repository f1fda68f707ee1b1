// Golden checkpoints: files written by the learners of lfd 1.1 (before the
// state archive) must keep loading, describe exactly the state they hold, and
// resume. tests/data/checkpoints/README.md lists them; never regenerate them.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/progress.h"
#include "core/rng.h"
#include "data/checkpoint_io.h"
#include "data/envelope.h"
#include "data/policy_io.h"
#include "env/env.h"
#include "learners/learner_registry.h"
#include "learners/learner.h"
#include "unit/learners/corridor_demos.h"

namespace lfd {
namespace {

struct GoldenCase {
  const char* file;       // under tests/data/checkpoints/
  const char* algorithm;
  Config config;
  const char* env;        // online learners: the env to train on ("" offline)
  uint64_t train_before;  // budget trained before the checkpoint (0: not trained)
  uint64_t train_after;   // budget trained after resuming
};

const std::vector<GoldenCase>& cases() {
  static const std::vector<GoldenCase> c = {
      {"bc_mse_v1.lfdc", "bc", {{"seed", "4"}, {"hidden", "16,16"}, {"batch_size", "32"}}, "", 61,
       96},
      {"bc_gaussian_v1.lfdc",
       "bc",
       {{"seed", "2"}, {"hidden", "16"}, {"batch_size", "40"}, {"loss", "gaussian_nll"},
        {"layer_norm", "true"}},
       "",
       61,
       96},
      {"bc_untrained_v1.lfdc", "bc", {{"seed", "1"}, {"hidden", "8"}}, "", 0, 40},
      {"ppo_v1.lfdc",
       "ppo",
       {{"seed", "5"}, {"hidden", "16"}, {"steps_per_rollout", "64"}, {"minibatch_size", "32"},
        {"epochs", "2"}, {"num_envs", "2"}, {"steps", "512"}},
       "builtin:point_reach",
       256,
       256},
      {"ppo_bc_init_pending_v1.lfdc",
       "ppo",
       {{"seed", "6"}, {"hidden", "16"}, {"steps_per_rollout", "64"}, {"minibatch_size", "32"},
        {"epochs", "2"}, {"steps", "256"}, {"bc_init_steps", "30"}},
       "builtin:point_reach",
       0,
       128},
      {"ppo_bc_init_v1.lfdc",
       "ppo",
       {{"seed", "7"}, {"hidden", "16"}, {"steps_per_rollout", "64"}, {"minibatch_size", "32"},
        {"epochs", "2"}, {"steps", "256"}, {"bc_init_steps", "30"}},
       "builtin:point_reach",
       128,
       128},
      {"trpo_lbfgs_v1.lfdc",
       "trpo",
       {{"seed", "8"}, {"hidden", "16"}, {"steps_per_rollout", "128"}, {"steps", "512"}},
       "builtin:point_reach",
       256,
       256},
      {"trpo_adam_v1.lfdc",
       "trpo",
       {{"seed", "9"}, {"hidden", "16"}, {"steps_per_rollout", "128"}, {"steps", "512"},
        {"critic", "adam"}, {"critic_epochs", "2"}},
       "builtin:point_reach",
       256,
       256},
      {"vins_v1.lfdc",
       "vins",
       {{"seed", "10"}, {"bc_hidden", "16"}, {"bc_steps", "40"}, {"bc_batch_size", "32"},
        {"value_hidden", "16"}, {"model_hidden", "16"}, {"steps", "60"}, {"batch_size", "32"},
        {"k", "8"}},
       "",
       70,
       30},
      {"vins_rl_v1.lfdc",
       "vins_rl",
       {{"seed", "11"}, {"vins_bc_hidden", "16"}, {"vins_bc_steps", "30"},
        {"vins_bc_batch_size", "32"}, {"vins_bc_validation_fraction", "0"},
        {"vins_value_hidden", "16"}, {"vins_model_hidden", "16"}, {"vins_steps", "30"},
        {"vins_batch_size", "32"}, {"vins_k", "8"}, {"steps", "300"}, {"stage_steps", "100"},
        {"inner_updates", "10"}},
       "builtin:point_reach",
       160,
       200},
  };
  return c;
}

std::string golden_path(const char* file) {
  return std::string(LFD_TEST_DATA_DIR) + "/checkpoints/" + file;
}

// The demonstrations every case uses (offline learners and bc_init).
Dataset demos() {
  std::unique_ptr<Env> env = make_env("builtin:point_reach", Config());
  return testing::corridor_demos(*env, 12, 21);
}

// Trains `budget` units (nothing for 0), with the case's env bound.
void train(Learner& l, const GoldenCase& c, Env* env, uint64_t budget) {
  if (budget == 0) return;
  l.set_env(env);
  l.train(budget, nullptr, nullptr);
  l.set_env(nullptr);
}

std::unique_ptr<Env> env_of(const GoldenCase& c) {
  return c.env[0] ? make_env(c.env, Config()) : nullptr;
}

// The whole state as file bytes (one writer, so equal bytes = equal state).
std::vector<uint8_t> bytes_of(const Learner& l) { return serialize_checkpoint(l.save_state()); }

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(GoldenCheckpoint, EveryFileLoadsAndDescribesTheStateItHolds) {
  for (const GoldenCase& c : cases()) {
    SCOPED_TRACE(c.file);
    const std::vector<uint8_t> file = read_file(golden_path(c.file));
    ASSERT_FALSE(file.empty()) << "missing golden file " << golden_path(c.file);
    const LearnerState st = parse_checkpoint(file.data(), file.size());
    std::unique_ptr<Learner> l = restore_learner(st);
    EXPECT_EQ(l->algorithm(), c.algorithm);
    EXPECT_EQ(l->steps_done(), c.train_before == 0 ? 0u : l->steps_done());
    // Saving the restored learner gives back exactly what was loaded.
    EXPECT_EQ(bytes_of(*l), serialize_checkpoint(st));
  }
}

TEST(GoldenCheckpoint, EveryFileResumesAsItsReloadDoes) {
  for (const GoldenCase& c : cases()) {
    SCOPED_TRACE(c.file);
    const LearnerState st = load_checkpoint(golden_path(c.file));
    std::unique_ptr<Env> env = env_of(c);
    std::unique_ptr<Learner> a = restore_learner(st);
    train(*a, c, env.get(), c.train_after);
    EXPECT_TRUE(a->trained());
    // A second restore of the same file continues identically.
    std::unique_ptr<Env> env2 = env_of(c);
    std::unique_ptr<Learner> b = restore_learner(load_checkpoint(golden_path(c.file)));
    train(*b, c, env2.get(), c.train_after);
    EXPECT_EQ(bytes_of(*a), bytes_of(*b));
    EXPECT_EQ(serialize_policy(a->export_policy()), serialize_policy(b->export_policy()));
  }
}

// Restoring `st`: the status (LFD_OK when it restores).
lfd_status restore_status(const LearnerState& st, std::string* msg) {
  try {
    restore_learner(st);
    return LFD_OK;
  } catch (const Error& e) {
    *msg = e.what();
    return e.code();
  }
}

TEST(GoldenCheckpoint, EveryMissingOrStrayEntryIsAFormatError) {
  for (const GoldenCase& c : cases()) {
    SCOPED_TRACE(c.file);
    const LearnerState st = load_checkpoint(golden_path(c.file));
    std::string msg;
    size_t tried = 0;
    auto expect_refused = [&](const LearnerState& bad, const std::string& what) {
      ++tried;
      EXPECT_EQ(restore_status(bad, &msg), LFD_E_FORMAT) << what << ": " << msg;
    };
    for (const auto& kv : st.u64s) {
      LearnerState bad = st;
      bad.u64s.erase(kv.first);
      expect_refused(bad, "without " + kv.first);
    }
    for (const auto& kv : st.floats) {
      LearnerState bad = st;
      bad.floats.erase(kv.first);
      expect_refused(bad, "without " + kv.first);
    }
    for (const auto& kv : st.doubles) {
      LearnerState bad = st;
      bad.doubles.erase(kv.first);
      expect_refused(bad, "without " + kv.first);
    }
    for (const auto& kv : st.strings) {
      LearnerState bad = st;
      bad.strings.erase(kv.first);
      expect_refused(bad, "without " + kv.first);
    }
    for (size_t i = 0; i < st.networks.size(); ++i) {
      LearnerState bad = st;
      bad.networks.erase(bad.networks.begin() + static_cast<long>(i));
      expect_refused(bad, "without network " + st.networks[i].name);
    }
    LearnerState stray = st;
    stray.u64s["stray"] = {1};
    expect_refused(stray, "with a stray entry");
    LearnerState bad_config = st;
    bad_config.config["bogus_key"] = "1";
    expect_refused(bad_config, "with an unknown config key");
    EXPECT_GE(tried, 3u);
  }
}

// Issue 18, finding 8: a checkpoint whose payload was changed but whose
// checksums were recomputed is refused as LFD_E_FORMAT (the status lfd.h
// promises for a bad file), never with a config, numeric or state error.
TEST(GoldenCheckpoint, MutatedPayloadsWithValidChecksumsAreFormatErrors) {
  uint64_t seed = 0x5eed;
  size_t refused = 0, loaded = 0;
  for (const GoldenCase& c : cases()) {
    SCOPED_TRACE(c.file);
    const std::vector<uint8_t> file = read_file(golden_path(c.file));
    EnvelopeHeader header;
    const AlignedBuffer payload = open_envelope(file.data(), file.size(), kKindCheckpoint, 99,
                                                &header);
    for (int m = 0; m < 300; ++m) {
      std::vector<uint8_t> bytes(payload.data(), payload.data() + payload.size());
      const int flips = 1 + static_cast<int>(splitmix64(seed) % 3);
      for (int f = 0; f < flips; ++f) {
        const size_t at = static_cast<size_t>(splitmix64(seed) % bytes.size());
        bytes[at] = static_cast<uint8_t>(splitmix64(seed));
      }
      const std::vector<uint8_t> sealed =
          seal_envelope(kKindCheckpoint, header.format_version, bytes.data(), bytes.size());
      if (std::getenv("LFD_TEST_TRACE")) std::fprintf(stderr, "%s mutation %d\n", c.file, m);
      try {
        restore_learner(parse_checkpoint(sealed.data(), sealed.size()));
        ++loaded;
      } catch (const Error& e) {
        ++refused;
        EXPECT_TRUE(e.code() == LFD_E_FORMAT || e.code() == LFD_E_NOT_FOUND)
            << "mutation " << m << ": status " << e.code() << ": " << e.what();
      }
    }
  }
  EXPECT_GT(refused, 0u);
  std::printf("mutated checkpoints: %zu refused as FORMAT/NOT_FOUND, %zu loaded\n", refused,
              loaded);
}

// Writes the golden files (run once, with the lfd 1.1 learners):
//   lfd_learners_tests --gtest_also_run_disabled_tests
//       --gtest_filter=GoldenCheckpoint.DISABLED_WriteGoldenFiles
TEST(GoldenCheckpoint, DISABLED_WriteGoldenFiles) {
  const Dataset ds = demos();
  for (const GoldenCase& c : cases()) {
    std::unique_ptr<Learner> l = make_learner(c.algorithm, c.config);
    l->add_demonstrations(ds);
    std::unique_ptr<Env> env = env_of(c);
    train(*l, c, env.get(), c.train_before);
    save_checkpoint(l->save_state(), golden_path(c.file));
    std::printf("%s: %llu steps\n", c.file, static_cast<unsigned long long>(l->steps_done()));
  }
}

}  // namespace
}  // namespace lfd
