#include "core/thread_error.h"

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace lfd {
namespace {

TEST(ThreadErrorTest, SetClearTruncateAndPerThread) {
  clear_thread_error();
  EXPECT_STREQ(thread_error(), "");
  set_thread_error("first");
  EXPECT_STREQ(thread_error(), "first");
  std::string other;
  std::thread([&] { other = thread_error(); }).join();
  EXPECT_EQ(other, "");  // another thread has its own message
  set_thread_error(std::string(5000, 'x').c_str());
  EXPECT_EQ(std::string(thread_error()).size(), 1023u);
  set_thread_error(nullptr);
  EXPECT_STREQ(thread_error(), "");
}

}  // namespace
}  // namespace lfd
