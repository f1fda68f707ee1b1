// The adapter loader, through lfd_env_create and a fake adapter library
// (tests/capi/fake_adapter.c) found through LFD_ADAPTER_PATH.
#include <cstdlib>
#include <string>

#include "capi/capi_test_util.h"

namespace {

class AdapterLoaderTest : public ::testing::Test {
 protected:
  void SetUp() override { setenv("LFD_ADAPTER_PATH", "/nonexistent:" LFD_FAKE_ADAPTER_DIR, 1); }
};

std::string read_list() {
  size_t len = 0;
  lfd_env_list(nullptr, 0, &len);
  std::string s(len + 1, '\0');
  if (lfd_env_list(&s[0], s.size(), &len) != LFD_OK) return "";
  s.resize(len);
  return s;
}

TEST_F(AdapterLoaderTest, CreatesAnAdapterTaskWithItsOptions) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("fakesim:counter?length=2", nullptr, &env));
  struct lfd_env_info info = LFD_ENV_INFO_INIT;
  ASSERT_LFD_OK(lfd_env_info(env, &info));
  EXPECT_EQ(info.obs_dim, 1u);
  EXPECT_EQ(info.has_expert, 1u);
  EXPECT_EQ(info.num_fields, 1u);
  // The canonical name carries the options.
  EXPECT_STREQ(info.name, "fakesim:counter?length=2");
  char name[LFD_NAME_MAX];
  uint32_t offset = 9, size = 0;
  ASSERT_LFD_OK(lfd_env_field(env, 0, name, &offset, &size));
  EXPECT_STREQ(name, "count");
  EXPECT_EQ(offset, 0u);
  EXPECT_EQ(size, 1u);

  float obs = -1, reward = 0, act = 0.25f, expert = 0;
  uint32_t flags = 0;
  ASSERT_LFD_OK(lfd_env_reset(env, 1, &obs));
  ASSERT_LFD_OK(lfd_env_expert_act(env, &obs, &expert));
  EXPECT_FLOAT_EQ(expert, 0.5f);
  ASSERT_LFD_OK(lfd_env_step(env, &act, &obs, &reward, &flags));
  EXPECT_FLOAT_EQ(reward, 0.25f);
  EXPECT_EQ(flags, 0u);
  ASSERT_LFD_OK(lfd_env_step(env, &act, &obs, &reward, &flags));
  EXPECT_EQ(flags & LFD_END_TERMINATED, LFD_END_TERMINATED);
  EXPECT_LFD_OK(lfd_env_destroy(env));
}

TEST_F(AdapterLoaderTest, CallbackMessagesReachTheHost) {
  lfd_env* env = nullptr;
  ASSERT_LFD_OK(lfd_env_create("fakesim:counter", nullptr, &env));
  float obs = 0, reward = 0, act = -1.0f;
  uint32_t flags = 0;
  ASSERT_LFD_OK(lfd_env_reset(env, 1, &obs));
  EXPECT_LFD_ERR(lfd_env_step(env, &act, &obs, &reward, &flags), LFD_E_CALLBACK,
                 "fakesim: the action -1 breaks me");
  lfd_env_destroy(env);
}

TEST_F(AdapterLoaderTest, AdapterErrorsKeepTheirStatusAndWords) {
  lfd_env* env = nullptr;
  EXPECT_LFD_ERR(lfd_env_create("fakesim:broken", nullptr, &env), LFD_E_FORMAT,
                 "XML Error at line 2");
  EXPECT_LFD_ERR(lfd_env_create("fakesim:nope", nullptr, &env), LFD_E_NOT_FOUND,
                 "known tasks: fakesim:counter");
  EXPECT_LFD_ERR(lfd_env_create("fakesim:counter?speed=3", nullptr, &env), LFD_E_CONFIG,
                 "unknown option 'speed'");
  EXPECT_EQ(env, nullptr);
}

TEST_F(AdapterLoaderTest, RefusesLibrariesThatAreNotAdaptersForThisLibrary) {
  lfd_env* env = nullptr;
  EXPECT_LFD_ERR(lfd_env_create("noentry:counter", nullptr, &env), LFD_E_UNSUPPORTED,
                 "is not an lfd adapter library: it has no symbol lfd_adapter_entry");
  EXPECT_LFD_ERR(lfd_env_create("wrongabi:counter", nullptr, &env), LFD_E_UNSUPPORTED,
                 "does not serve this liblfd");
  EXPECT_LFD_ERR(lfd_env_create("absent:counter", nullptr, &env), LFD_E_UNSUPPORTED,
                 "needs the adapter library liblfd_absent.so, which was not found in "
                 "/nonexistent, " LFD_FAKE_ADAPTER_DIR);
}

TEST_F(AdapterLoaderTest, ListsAndDescribesAdapterTasks) {
  const std::string list = read_list();
  EXPECT_NE(list.find("builtin:point_reach"), std::string::npos) << list;
  EXPECT_NE(list.find("fakesim:counter"), std::string::npos) << list;
  EXPECT_NE(list.find("fakesim:broken"), std::string::npos) << list;
  // Libraries that do not load are left out.
  EXPECT_EQ(list.find("noentry:"), std::string::npos) << list;

  char buf[256];
  size_t len = 0;
  ASSERT_LFD_OK(lfd_env_describe("fakesim:counter?length=9", buf, sizeof buf, &len));
  EXPECT_STREQ(buf, "length=3 [1..100]: steps per episode");
  EXPECT_LFD_ERR(lfd_env_describe("fakesim:nope", buf, sizeof buf, &len), LFD_E_NOT_FOUND,
                 "fakesim has no task 'nope'");
}

TEST(EnvDescribeTest, DescribesBuiltinOptions) {
  char buf[1024];
  size_t len = 0;
  ASSERT_LFD_OK(lfd_env_describe("builtin:mountain_car", buf, sizeof buf, &len));
  const std::string d = buf;
  EXPECT_NE(d.find("actions=discrete (discrete|continuous)"), std::string::npos) << d;
  EXPECT_NE(d.find("reward="), std::string::npos) << d;
  EXPECT_NE(d.find("horizon="), std::string::npos) << d;
  EXPECT_LFD_ERR(lfd_env_describe("builtin:nope", buf, sizeof buf, &len), LFD_E_NOT_FOUND,
                 "nope");
  EXPECT_LFD_ERR(lfd_env_describe("builtin:mountain_car", buf, 4, &len), LFD_E_INVALID_ARGUMENT,
                 "too small");
  EXPECT_EQ(len, d.size());
}

TEST(ConfigKeyTest, ListsKeysInOrder) {
  lfd_config* cfg = nullptr;
  ASSERT_LFD_OK(lfd_config_create(&cfg));
  ASSERT_LFD_OK(lfd_config_parse(cfg, "b=2;a=1"));
  char buf[16];
  size_t len = 0;
  ASSERT_LFD_OK(lfd_config_key(cfg, 0, buf, sizeof buf, &len));
  EXPECT_STREQ(buf, "a");
  ASSERT_LFD_OK(lfd_config_key(cfg, 1, buf, sizeof buf, &len));
  EXPECT_STREQ(buf, "b");
  EXPECT_LFD_ERR(lfd_config_key(cfg, 2, buf, sizeof buf, &len), LFD_E_NOT_FOUND, "past the last");
  EXPECT_LFD_ERR(lfd_config_key(nullptr, 0, buf, sizeof buf, &len), LFD_E_INVALID_HANDLE, "cfg");
  lfd_config_destroy(cfg);
}

TEST(SetErrorTest, SetsTheMessageAndReturnsTheStatus) {
  EXPECT_EQ(lfd_set_error(LFD_E_FORMAT, "adapter words"), LFD_E_FORMAT);
  EXPECT_STREQ(lfd_last_error(), "adapter words");
  EXPECT_EQ(lfd_set_error(LFD_E_IO, nullptr), LFD_E_IO);
  EXPECT_STREQ(lfd_last_error(), "LFD_E_IO");
}

}  // namespace
