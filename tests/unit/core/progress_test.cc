#include "core/progress.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace lfd {
namespace {

struct Seen {
  int calls = 0;
  uint64_t last_done = 0, total = 0;
  int stop_after = -1;
};

int32_t record(const lfd_progress* p, void* user) {
  Seen* s = static_cast<Seen*>(user);
  s->calls++;
  s->last_done = p->done;
  s->total = p->total;
  return s->stop_after >= 0 && s->calls > s->stop_after ? 1 : 0;
}

TEST(ProgressTest, ReportsAreRateLimitedButForcedOnesAlwaysGoThrough) {
  Seen s;
  ProgressReporter p(record, &s, "train", 100, /*interval_seconds=*/3600);
  p.report(1);
  p.report(2);
  EXPECT_EQ(s.calls, 0);
  p.report(3, NAN, NAN, true);
  EXPECT_EQ(s.calls, 1);
  EXPECT_EQ(s.last_done, 3u);
  EXPECT_EQ(s.total, 100u);
}

TEST(ProgressTest, OffsetMakesDoneRelativeToTheCall) {
  Seen s;
  ProgressReporter p(record, &s, "train", 10, 0.0);
  p.set_offset(40);
  p.report(45);
  EXPECT_EQ(s.last_done, 5u);
}

TEST(ProgressTest, NonZeroFromTheHostCancels) {
  Seen s;
  s.stop_after = 0;
  ProgressReporter p(record, &s, "record", 10, 0.0);
  try {
    p.report(1);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_CANCELLED);
  }
}

TEST(ProgressTest, NoCallbackIsANoOp) {
  ProgressReporter p(nullptr, nullptr, "eval", 1, 0.0);
  EXPECT_NO_THROW(p.report(1, NAN, NAN, true));
}

}  // namespace
}  // namespace lfd
