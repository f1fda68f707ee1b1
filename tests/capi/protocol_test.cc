// The protocols of lfd 1.2 (lfd.h, "Conventions"): strings and bytes out with
// LFD_E_BUFFER_TOO_SMALL, every list read by index up to LFD_LIST_END, output
// structs that grow, options structs initialised by lfd_*_options_init and
// carrying their callback. The 1.0 calls keep their documented statuses.
#include <cstddef>
#include <cstring>
#include <set>

#include "capi/capi_test_util.h"

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= s.size()) {
    size_t e = s.find(',', b);
    if (e == std::string::npos) e = s.size();
    out.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

// Every item of a string list read with the 1.2 protocol; checks that the
// end is LFD_LIST_END with no error message, also for indices far past it.
template <typename F>
std::vector<std::string> read_list(F at) {
  std::vector<std::string> out;
  for (uint32_t i = 0;; ++i) {
    char buf[512];
    size_t n = 0;
    const lfd_status s = at(i, buf, sizeof buf, &n);
    if (s == LFD_LIST_END) {
      EXPECT_STREQ(lfd_last_error(), "") << "LFD_LIST_END is not an error";
      EXPECT_EQ(at(i + 1000, buf, sizeof buf, &n), LFD_LIST_END);
      return out;
    }
    EXPECT_EQ(s, LFD_OK) << lfd_last_error();
    if (s != LFD_OK || i > 10000) return out;
    EXPECT_EQ(n, std::strlen(buf));
    out.emplace_back(buf);
  }
}

// The 1.2 buffer protocol on one string getter: a query with (NULL, 0), a
// buffer one byte short, and an exact fit.
template <typename F>
void expect_buffer_protocol(F get, const std::string& want) {
  size_t n = 12345;
  EXPECT_EQ(get(nullptr, 0, &n), LFD_OK) << lfd_last_error();
  EXPECT_EQ(n, want.size());
  std::vector<char> buf(want.size() + 1, 'x');
  n = 0;
  EXPECT_EQ(get(buf.data(), want.size(), &n), LFD_E_BUFFER_TOO_SMALL);
  EXPECT_EQ(n, want.size()) << "the needed length is written";
  EXPECT_NE(std::string(lfd_last_error()).find("too small"), std::string::npos);
  EXPECT_EQ(buf[0], 'x') << "nothing is written into a buffer that is too small";
  EXPECT_EQ(get(buf.data(), buf.size(), &n), LFD_OK) << lfd_last_error();
  EXPECT_EQ(std::string(buf.data()), want);
}

class Protocol : public ::testing::Test {
 protected:
  void SetUp() override {
    ds_ = lfd_test::point_reach_demos(4, 0.0f, 0);
    ASSERT_NE(ds_, nullptr);
    lfd_dataset* worse = lfd_test::point_reach_demos(3, 0.5f, 2);
    ASSERT_NE(worse, nullptr);
    ASSERT_LFD_OK(lfd_dataset_append(ds_, worse));
    lfd_dataset_destroy(worse);
    ASSERT_LFD_OK(lfd_dataset_set_metadata(ds_, "task", "reach"));
    ASSERT_LFD_OK(lfd_dataset_set_metadata(ds_, "generator", "protocol_test"));
    ASSERT_LFD_OK(lfd_dataset_set_field(ds_, "mine", 1, 3));
    policy_ = lfd_test::train_bc(ds_, 50);
    ASSERT_NE(policy_, nullptr);
    ASSERT_LFD_OK(lfd_env_create("builtin:point_reach", nullptr, &env_));
  }
  void TearDown() override {
    lfd_env_destroy(env_);
    lfd_policy_destroy(policy_);
    lfd_dataset_destroy(ds_);
  }
  lfd_dataset* ds_ = nullptr;
  lfd_policy* policy_ = nullptr;
  lfd_env* env_ = nullptr;
};

TEST_F(Protocol, BufferTooSmallHasItsOwnStatusInTheNewCalls) {
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_set(cfg, "hidden", "64,64"));
  expect_buffer_protocol(
      [&](char* b, size_t c, size_t* n) { return lfd_config_value(cfg, "hidden", b, c, n); },
      "64,64");
  expect_buffer_protocol(
      [&](char* b, size_t c, size_t* n) { return lfd_dataset_metadata(ds_, "task", b, c, n); },
      "reach");
  char md[4096];
  ASSERT_LFD_OK(lfd_policy_get_metadata(policy_, "sdk_version", md, sizeof md, nullptr));
  expect_buffer_protocol(
      [&](char* b, size_t c, size_t* n) {
        return lfd_policy_metadata(policy_, "sdk_version", b, c, n);
      },
      md);
  std::vector<char> desc(65536);
  ASSERT_LFD_OK(lfd_env_describe("builtin:point_reach", desc.data(), desc.size(), nullptr));
  expect_buffer_protocol(
      [&](char* b, size_t c, size_t* n) {
        return lfd_env_description("builtin:point_reach", b, c, n);
      },
      desc.data());
  EXPECT_EQ(lfd_config_value(cfg, "missing", md, sizeof md, nullptr), LFD_E_NOT_FOUND);

  // The 1.0 calls keep LFD_E_INVALID_ARGUMENT, with the needed length.
  char small[3];
  size_t n = 0;
  EXPECT_EQ(lfd_config_get(cfg, "hidden", small, sizeof small, &n), LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(n, 5u);
  EXPECT_EQ(lfd_dataset_get_metadata(ds_, "task", small, sizeof small, &n),
            LFD_E_INVALID_ARGUMENT);
  EXPECT_EQ(lfd_config_get(cfg, "hidden", nullptr, 0, &n), LFD_E_INVALID_ARGUMENT)
      << "a 1.0 call does not take (NULL, 0) as a query";
  lfd_config_destroy(cfg);
}

TEST_F(Protocol, SerializeWritesTheSizeAndRoundTrips) {
  size_t size = 0;
  ASSERT_LFD_OK(lfd_policy_serialize(policy_, nullptr, 0, &size));
  ASSERT_GT(size, 64u);
  std::vector<unsigned char> bytes(size, 0xAB);
  size_t got = 0;
  EXPECT_EQ(lfd_policy_serialize(policy_, bytes.data(), size - 1, &got), LFD_E_BUFFER_TOO_SMALL);
  EXPECT_EQ(got, size);
  EXPECT_EQ(bytes[0], 0xAB);
  ASSERT_LFD_OK(lfd_policy_serialize(policy_, bytes.data(), size, &got));
  lfd_policy* back = nullptr;
  ASSERT_LFD_OK(lfd_policy_load_memory(bytes.data(), size, &back));
  float obs[6] = {0.1f, -0.2f, 0.3f, 0.0f, 0.5f, 0.5f}, a[2], b[2];
  ASSERT_LFD_OK(lfd_policy_act(policy_, obs, a));
  ASSERT_LFD_OK(lfd_policy_act(back, obs, b));
  EXPECT_EQ(0, std::memcmp(a, b, sizeof a));
  lfd_policy_destroy(back);
  EXPECT_EQ(lfd_policy_save_memory(policy_, bytes.data(), size - 1, &got), LFD_E_INVALID_ARGUMENT)
      << "the 1.0 call keeps its status";
}

TEST_F(Protocol, EveryListReadsByIndexToListEnd) {
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_parse(cfg, "steps=5;hidden=8;lr=0.1"));
  EXPECT_EQ(read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
              return lfd_config_key_at(cfg, i, b, c, n);
            }),
            (std::vector<std::string>{"hidden", "lr", "steps"}));
  lfd_config_destroy(cfg);

  EXPECT_EQ(read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
              return lfd_dataset_metadata_key_at(ds_, i, b, c, n);
            }),
            (std::vector<std::string>{"generator", "task"}));

  // Policy metadata keys: the same as the 1.0 call lists until NOT_FOUND.
  std::vector<std::string> old_keys;
  for (uint32_t i = 0;; ++i) {
    char buf[256];
    const lfd_status s = lfd_policy_metadata_key(policy_, i, buf, sizeof buf, nullptr);
    if (s == LFD_E_NOT_FOUND) break;
    ASSERT_LFD_OK(s);
    old_keys.emplace_back(buf);
  }
  EXPECT_FALSE(old_keys.empty());
  EXPECT_EQ(read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
              return lfd_policy_metadata_key_at(policy_, i, b, c, n);
            }),
            old_keys);

  // Env specs and algorithms: the items of the comma-joined 1.0 lists.
  std::vector<char> joined(65536);
  ASSERT_LFD_OK(lfd_env_list(joined.data(), joined.size(), nullptr));
  EXPECT_EQ(read_list([&](uint32_t i, char* b, size_t c, size_t* n) {
              return lfd_env_spec_at(i, b, c, n);
            }),
            split_commas(joined.data()));
  ASSERT_LFD_OK(lfd_learner_list(joined.data(), joined.size(), nullptr));
  const std::vector<std::string> algos = read_list(
      [&](uint32_t i, char* b, size_t c, size_t* n) { return lfd_learner_algorithm_at(i, b, c, n); });
  EXPECT_EQ(algos, split_commas(joined.data()));
  EXPECT_NE(std::find(algos.begin(), algos.end(), "sprinql"), algos.end());
}

TEST_F(Protocol, FieldsLevelsAndEpisodesByIndex) {
  char name[64];
  size_t len = 0;
  uint32_t off = 0, size = 0;
  struct lfd_dataset_info di = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds_, &di));
  ASSERT_GE(di.num_fields, 2u);
  const uint32_t last = di.num_fields - 1;  // "mine", set after the env's fields
  ASSERT_LFD_OK(lfd_dataset_field_at(ds_, last, name, sizeof name, &len, &off, &size));
  EXPECT_STREQ(name, "mine");
  EXPECT_EQ(len, 4u);
  EXPECT_EQ(off, 1u);
  EXPECT_EQ(size, 3u);
  for (uint32_t i = 0; i < di.num_fields; ++i) {
    char old[LFD_NAME_MAX];
    uint32_t off1 = 0, size1 = 0;
    ASSERT_LFD_OK(lfd_dataset_field(ds_, i, old, &off1, &size1));
    ASSERT_LFD_OK(lfd_dataset_field_at(ds_, i, name, sizeof name, nullptr, &off, &size));
    EXPECT_STREQ(old, name);
    EXPECT_EQ(off1, off);
    EXPECT_EQ(size1, size);
  }
  EXPECT_EQ(lfd_dataset_field_at(ds_, di.num_fields, name, sizeof name, &len, &off, &size),
            LFD_LIST_END);
  EXPECT_EQ(lfd_dataset_field_at(ds_, last, name, 3, &len, nullptr, nullptr),
            LFD_E_BUFFER_TOO_SMALL);
  ASSERT_LFD_OK(lfd_dataset_field_at(ds_, last, nullptr, 0, &len, &off, nullptr))
      << "no name buffer: a query of the offset, size and name length";
  EXPECT_EQ(len, 4u);

  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env_, &info));
  uint32_t fields = 0;
  while (lfd_env_field_at(env_, fields, name, sizeof name, nullptr, &off, &size) == LFD_OK) {
    char old[LFD_NAME_MAX];
    uint32_t off1 = 0, size1 = 0;
    ASSERT_LFD_OK(lfd_env_field(env_, fields, old, &off1, &size1));
    EXPECT_STREQ(old, name);
    EXPECT_EQ(off1, off);
    EXPECT_EQ(size1, size);
    ++fields;
  }
  EXPECT_EQ(fields, info.num_fields);
  EXPECT_EQ(lfd_env_field_at(env_, fields, name, sizeof name, nullptr, &off, &size), LFD_LIST_END);

  ASSERT_EQ(di.num_levels, 2u);
  std::vector<int32_t> levels;
  lfd_level_info li = LFD_LEVEL_INFO_INIT;
  for (uint32_t i = 0; lfd_dataset_level_at(ds_, i, &li) == LFD_OK; ++i) levels.push_back(li.level);
  EXPECT_EQ(levels, (std::vector<int32_t>{0, 2}));
  EXPECT_EQ(lfd_dataset_level_at(ds_, 2, &li), LFD_LIST_END);
  EXPECT_EQ(lfd_dataset_level_info(ds_, 2, &li), LFD_E_INVALID_ARGUMENT) << "the 1.0 call";

  lfd_episode_info ei = LFD_EPISODE_INFO_INIT;
  uint64_t episodes = 0;
  while (lfd_dataset_episode_at(ds_, episodes, &ei) == LFD_OK) ++episodes;
  EXPECT_EQ(episodes, di.episodes);
  EXPECT_EQ(lfd_dataset_episode_at(ds_, episodes, &ei), LFD_LIST_END);
  EXPECT_EQ(lfd_dataset_episode_at(ds_, 0, nullptr), LFD_E_INVALID_ARGUMENT);
}

// An output struct inside a larger buffer: a caller whose header is newer
// than the library (struct_size beyond sizeof) gets this library's fields
// and its extra bytes untouched; a size below the 1.0 size is refused.
template <typename T, typename F>
void expect_struct_growth(F call) {
  struct Padded {
    T s;
    unsigned char extra[24];
  } p;
  std::memset(&p, 0xCD, sizeof p);
  p.s.struct_size = static_cast<uint32_t>(sizeof(T) + sizeof p.extra);
  ASSERT_EQ(call(&p.s), LFD_OK) << lfd_last_error();
  EXPECT_EQ(p.s.struct_size, sizeof(T)) << "struct_size says how much the library wrote";
  for (unsigned char c : p.extra) ASSERT_EQ(c, 0xCD) << "bytes past the library's struct";
  std::memset(&p, 0, sizeof p);
  p.s.struct_size = 8;
  EXPECT_LFD_ERR(call(&p.s), LFD_E_INVALID_ARGUMENT, "struct_size");
}

TEST_F(Protocol, OutputStructsFromANewerHeader) {
  expect_struct_growth<struct lfd_dataset_info>(
      [&](struct lfd_dataset_info* o) { return lfd_dataset_info(ds_, o); });
  expect_struct_growth<lfd_level_info>([&](lfd_level_info* o) { return lfd_dataset_level_at(ds_, 0, o); });
  expect_struct_growth<lfd_episode_info>(
      [&](lfd_episode_info* o) { return lfd_dataset_episode_info(ds_, 0, o); });
  expect_struct_growth<struct lfd_env_info>([&](struct lfd_env_info* o) { return lfd_env_info(env_, o); });
  expect_struct_growth<struct lfd_policy_info>(
      [&](struct lfd_policy_info* o) { return lfd_policy_info(policy_, o); });
  expect_struct_growth<lfd_eval_result>(
      [&](lfd_eval_result* o) { return lfd_evaluate(policy_, env_, 1, 0, o); });
}

TEST(ProtocolOptions, InitWritesTheDefaultsForTheCallersSize) {
  const lfd_record_options want = LFD_RECORD_OPTIONS_INIT;
  lfd_record_options o;
  std::memset(&o, 0x5A, sizeof o);
  ASSERT_LFD_OK(lfd_record_options_init(&o, sizeof o));
  EXPECT_EQ(0, std::memcmp(&o, &want, sizeof o));

  // A 1.0 caller's struct ends before random_prob: nothing past it is written.
  const size_t v1 = offsetof(lfd_record_options, random_prob);
  std::memset(&o, 0x5A, sizeof o);
  ASSERT_LFD_OK(lfd_record_options_init(&o, v1));
  EXPECT_EQ(o.struct_size, v1);
  EXPECT_EQ(o.episodes, want.episodes);
  const unsigned char* bytes = reinterpret_cast<const unsigned char*>(&o);
  for (size_t i = v1; i < sizeof o; ++i) ASSERT_EQ(bytes[i], 0x5A) << "byte " << i;
  EXPECT_LFD_ERR(lfd_record_options_init(&o, v1 - 1), LFD_E_INVALID_ARGUMENT, "size");
  EXPECT_LFD_ERR(lfd_record_options_init(nullptr, sizeof o), LFD_E_INVALID_ARGUMENT, "options");

  const lfd_eval_options ewant = LFD_EVAL_OPTIONS_INIT;
  lfd_eval_options e;
  std::memset(&e, 0x5A, sizeof e);
  ASSERT_LFD_OK(lfd_eval_options_init(&e, sizeof e));
  EXPECT_EQ(0, std::memcmp(&e, &ewant, sizeof e));
  EXPECT_EQ(e.episodes, 10u);
  EXPECT_EQ(e.progress, nullptr);
}

struct Counter {
  int calls = 0;
  uint64_t last_done = 0, total = 0;
  int stop_after = -1;
};

int32_t count_progress(const lfd_progress* p, void* user) {
  Counter* c = static_cast<Counter*>(user);
  ++c->calls;
  c->last_done = p->done;
  c->total = p->total;
  EXPECT_STREQ(p->phase, "eval");
  return (c->stop_after >= 0 && c->calls > c->stop_after) ? 1 : 0;
}

TEST_F(Protocol, EvalOptionsCarryTheCallback) {
  lfd_eval_options o = LFD_EVAL_OPTIONS_INIT;
  o.episodes = 3;
  o.seed = 7;
  Counter c;
  o.progress = count_progress;
  o.user = &c;
  lfd_eval_result r = LFD_EVAL_RESULT_INIT;
  ASSERT_LFD_OK(lfd_eval(policy_, env_, &o, &r));
  EXPECT_EQ(r.episodes, 3u);
  EXPECT_GT(c.calls, 0);
  EXPECT_EQ(c.total, 3u);
  EXPECT_EQ(c.last_done, 3u);
  lfd_eval_result same = LFD_EVAL_RESULT_INIT;
  ASSERT_LFD_OK(lfd_evaluate(policy_, env_, 3, 7, &same));
  EXPECT_EQ(r.mean_return, same.mean_return) << "lfd_eval runs what lfd_evaluate runs";

  Counter stop;
  stop.stop_after = 0;  // reports are throttled: stop at the first one
  o.user = &stop;
  o.episodes = 5;
  EXPECT_EQ(lfd_eval(policy_, env_, &o, &r), LFD_E_CANCELLED);

  ASSERT_LFD_OK(lfd_eval(policy_, env_, nullptr, &r)) << "NULL options: the defaults";
  EXPECT_EQ(r.episodes, 10u);
  o.struct_size = 4;
  EXPECT_LFD_ERR(lfd_eval(policy_, env_, &o, &r), LFD_E_INVALID_ARGUMENT, "struct_size");
}

TEST_F(Protocol, RecordReadsA10OptionsStruct) {
  // A 1.0 caller: the struct ends before random_prob, so the bytes after it
  // (garbage here) must not be read.
  struct {
    lfd_record_options o;
  } s;
  std::memset(&s, 0xFF, sizeof s);
  ASSERT_LFD_OK(lfd_record_options_init(&s.o, offsetof(lfd_record_options, random_prob)));
  s.o.episodes = 2;
  lfd_dataset* ds = nullptr;
  ASSERT_LFD_OK(lfd_dataset_create_for_env(env_, &ds));
  ASSERT_LFD_OK(lfd_record(env_, nullptr, &s.o, ds, nullptr, nullptr));
  struct lfd_dataset_info di = LFD_DATASET_INFO_INIT;
  ASSERT_LFD_OK(lfd_dataset_info(ds, &di));
  EXPECT_EQ(di.episodes, 2u) << "max_steps past the 1.0 size is not read (0xFF.. would cut)";
  lfd_dataset_destroy(ds);
}

}  // namespace
