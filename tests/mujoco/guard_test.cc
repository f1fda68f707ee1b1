#include "mj_guard.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "adapter_error.h"
#include "mujoco/mj_test_util.h"

namespace lfd_mujoco {
namespace {

using lfd_adapter::AdapterError;

std::atomic<int> g_host_errors{0};
void host_error(const char*) { ++g_host_errors; }
void host_warning(const char*) {}

template <typename Fn>
AdapterError catch_error(Fn&& fn) {
  try {
    fn();
  } catch (const AdapterError& e) {
    return e;
  }
  ADD_FAILURE() << "no AdapterError thrown";
  return AdapterError(LFD_OK, "");
}

TEST(MjGuard, ErrorBecomesExceptionWithMuJoCoMessage) {
  const AdapterError e = catch_error([] { guarded("test call", [] { mju_error("boom 42"); }); });
  EXPECT_EQ(e.status(), LFD_E_INTERNAL);
  EXPECT_NE(std::string(e.what()).find("boom 42"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("test call"), std::string::npos) << e.what();
}

TEST(MjGuard, CallerNamesTheStatus) {
  const AdapterError e =
      catch_error([] { guarded("x", LFD_E_FORMAT, [] { mju_error("bad"); }); });
  EXPECT_EQ(e.status(), LFD_E_FORMAT);
}

TEST(MjGuard, RestoresHostHandlersAndDoesNotCallThem) {
  mju_user_error = host_error;
  mju_user_warning = host_warning;
  g_host_errors = 0;
  EXPECT_THROW(guarded("x", [] { mju_error("inside"); }), AdapterError);
  int calls = 0;
  guarded("y", [&calls] { ++calls; });
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(g_host_errors.load(), 0);
  EXPECT_EQ(mju_user_error, &host_error);
  EXPECT_EQ(mju_user_warning, &host_warning);
  mju_user_error = nullptr;
  mju_user_warning = nullptr;
  guarded("z", [] {});
  EXPECT_EQ(mju_user_error, nullptr);
  EXPECT_EQ(mju_user_warning, nullptr);
}

TEST(MjGuard, WarningsAreCapturedNotPrinted) {
  clear_warning();
  guarded("w", [] {
    mju_warning("first warning");
    mju_warning("second warning");
  });
  EXPECT_EQ(warning_count(), 2);
  EXPECT_STREQ(last_warning(), "first warning");
  clear_warning();
  EXPECT_STREQ(last_warning(), "");
}

TEST(MjGuard, NestedGuardsCatchInnermost) {
  bool inner_caught = false;
  guarded("outer", [&inner_caught] {
    try {
      guarded("inner", [] { mju_error("deep"); });
    } catch (const AdapterError&) {
      inner_caught = true;
    }
  });
  EXPECT_TRUE(inner_caught);
  EXPECT_THROW(guarded("outer", [] { mju_error("outer"); }), AdapterError);
}

TEST(MjGuard, ThreadsCatchTheirOwnErrors) {
  std::atomic<int> wrong{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t) {
    threads.emplace_back([t, &wrong] {
      const std::string mine = "thread " + std::to_string(t);
      for (int i = 0; i < 2000; ++i) {
        try {
          if (i % 2 == 0) {
            guarded("t", [&mine] { mju_error(mine.c_str()); });
            ++wrong;
          } else {
            guarded("t", [] {});
          }
        } catch (const AdapterError& e) {
          if (std::string(e.what()).find(mine) == std::string::npos) ++wrong;
        }
      }
    });
  }
  for (std::thread& th : threads) th.join();
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(mju_user_error, nullptr);
}

// A host thread's own MuJoCo warnings (outside any guarded call) go to the
// host's handler while guarded calls on another thread install and restore
// the hooks around it, also in the moment after the last guarded call has
// restored the host's hook while the host thread is already in the adapter's
// handler: the saved handler is read atomically and not cleared on leave
// (it was, and the warning then went to MUJOCO_LOG.TXT instead; for an error,
// to exit(1)). Under ThreadSanitizer the unsynchronized read was a reported
// data race.
std::atomic<int> g_host_warnings{0};
void counting_host_warning(const char*) { ++g_host_warnings; }

TEST(MjGuard, AnUnguardedThreadsWarningsReachTheHostWhileOthersEnterAndLeave) {
  g_host_warnings = 0;
  mju_user_warning = counting_host_warning;
  constexpr int kWarnings = 3000;
  std::atomic<bool> host_done{false};
  std::thread guarded_calls([&] {
    while (!host_done.load()) guarded("t", [] {});
  });
  std::thread host([&] {
    for (int i = 0; i < kWarnings; ++i) mju_warning("the host's own warning");
    host_done = true;
  });
  host.join();
  guarded_calls.join();
  EXPECT_EQ(g_host_warnings.load(), kWarnings);
  EXPECT_EQ(mju_user_warning, counting_host_warning);  // restored after the last guarded call
  mju_user_warning = nullptr;
}

TEST(MjGuard, BrokenXmlIsFormatErrorWithMuJoCoMessage) {
  const std::string path = lfd_mujoco_test::write_temp("<mujoco><worldbody><body><geom "
                                                       "type='nosuchtype'/></body></worldbody>"
                                                       "</mujoco>");
  const AdapterError e = catch_error([&] { load_xml(path.c_str(), nullptr); });
  EXPECT_EQ(e.status(), LFD_E_FORMAT);
  EXPECT_NE(std::string(e.what()).find("nosuchtype"), std::string::npos) << e.what();
  std::remove(path.c_str());
}

// mjcb_control is called inside mj_step: an error there is a guarded
// error, and the data stays usable.
void control_error(const mjModel*, mjData*) { mju_error("injected control error"); }

TEST(MjGuard, ErrorInsideMjStepIsCaughtAndDataStaysUsable) {
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = make_data(m);
  const int pstack = d->pstack;
  mjcb_control = control_error;
  const AdapterError e = catch_error([&] { step(m, d, 3); });
  mjcb_control = nullptr;
  EXPECT_NE(std::string(e.what()).find("injected control error"), std::string::npos);
  EXPECT_EQ(d->pstack, pstack);
  reset_data(m, d);
  step(m, d, 10);
  EXPECT_NEAR(d->time, 0.1, 1e-9);
  delete_data(d);
  delete_model(m);
}

TEST(MjGuard, StackOverflowIsAnError) {
  // A stack too small for one step: mj_stackAlloc raises mju_error. In the
  // compiler (which runs the model once) that is a refused model...
  std::string xml = lfd_mujoco_test::kCartXml;
  xml.insert(xml.find("<option"), "<size nstack=\"20\"/>\n  ");
  const std::string path = lfd_mujoco_test::write_temp(xml);
  const AdapterError e = catch_error([&] { load_xml(path.c_str(), nullptr); });
  EXPECT_EQ(e.status(), LFD_E_FORMAT);
  EXPECT_NE(std::string(e.what()).find("Stack overflow"), std::string::npos) << e.what();
  std::remove(path.c_str());
  // ... and in mj_step a guarded error (the stack shrunk by hand).
  mjModel* m = lfd_mujoco_test::load_text(lfd_mujoco_test::kCartXml);
  ASSERT_NE(m, nullptr);
  mjData* d = make_data(m);
  const int nstack = d->nstack;
  d->nstack = d->pstack + 5;
  const AdapterError s = catch_error([&] { step(m, d, 1); });
  EXPECT_NE(std::string(s.what()).find("Stack overflow"), std::string::npos) << s.what();
  d->nstack = nstack;
  reset_data(m, d);
  step(m, d, 2);
  delete_data(d);
  delete_model(m);
}

TEST(MjGuard, DeleteNullIsNoOp) {
  delete_model(nullptr);
  delete_data(nullptr);
}

}  // namespace
}  // namespace lfd_mujoco
