// A save killed at any moment leaves the old file or the new one, never
// anything else (issue 18, "kill test"): a child process saves two datasets
// in turn onto one path, in a loop, and is SIGKILLed at random moments, 1000
// times; after each kill the path holds exactly one of the two images.
// Temporaries a killed save leaves beside the target are counted and removed
// (nothing can delete them at SIGKILL; they never replace the target).
#include <dirent.h>
#include <signal.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>

#include "capi/capi_test_util.h"

using lfd_test::point_reach_demos;
using lfd_test::read_all;
using lfd_test::TempDir;

namespace {

size_t remove_temporaries(const std::string& dir) {
  size_t n = 0;
  DIR* d = opendir(dir.c_str());
  if (!d) return 0;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.find(".tmp-") != std::string::npos) {
      ::unlink((dir + "/" + name).c_str());
      ++n;
    }
  }
  closedir(d);
  return n;
}

TEST(KillTest, ASaveKilledAtAnyMomentLeavesTheOldOrTheNewFile) {
  TempDir dir;
  lfd_dataset* a = point_reach_demos(2);
  lfd_dataset* b = point_reach_demos(7, 0.3f, 1);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  const std::string pa = dir.file("a.lfdd"), pb = dir.file("b.lfdd"), target = dir.file("t.lfdd");
  ASSERT_LFD_OK(lfd_dataset_save(a, pa.c_str()));
  ASSERT_LFD_OK(lfd_dataset_save(b, pb.c_str()));
  const std::vector<unsigned char> image_a = read_all(pa), image_b = read_all(pb);
  ASSERT_NE(image_a, image_b);
  ASSERT_LFD_OK(lfd_dataset_save(a, target.c_str()));

  // The kill window: three times the slowest of a few saves here (at least
  // 3 ms), so that kills fall inside and between saves however slow this
  // machine or build is (a sanitized build under load saves far slower).
  long window_ns = 3000000;
  for (int i = 0; i < 5; ++i) {
    timespec t0{}, t1{};
    clock_gettime(CLOCK_MONOTONIC, &t0);
    ASSERT_LFD_OK(lfd_dataset_save(i % 2 ? a : b, target.c_str()));
    clock_gettime(CLOCK_MONOTONIC, &t1);
    const long ns = (t1.tv_sec - t0.tv_sec) * 1000000000L + (t1.tv_nsec - t0.tv_nsec);
    window_ns = std::max(window_ns, 3 * ns);
  }
  ASSERT_LFD_OK(lfd_dataset_save(a, target.c_str()));
  uint64_t rng = 12345;
  int kills = 0, saw_a = 0, saw_b = 0;
  size_t temporaries = 0;
  for (int round = 0; round < 1000; ++round) {
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      for (int i = 0;; ++i)
        if (lfd_dataset_save(i % 2 ? a : b, target.c_str()) != LFD_OK) _exit(3);
    }
    rng = rng * 6364136223846793005ull + 1442695040888963407ull;
    const long delay = static_cast<long>((rng >> 33) % static_cast<uint64_t>(window_ns));
    timespec ts{delay / 1000000000L, delay % 1000000000L};
    nanosleep(&ts, nullptr);
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the child stopped by itself: status " << status;
    ++kills;
    const std::vector<unsigned char> now = read_all(target);
    if (now == image_a) {
      ++saw_a;
    } else if (now == image_b) {
      ++saw_b;
    } else {
      FAIL() << "after kill " << round << " the file is neither image (" << now.size()
             << " bytes)";
    }
    temporaries += remove_temporaries(dir.path());
  }
  // Both images were seen: the kills really fell between and inside saves.
  EXPECT_GT(saw_a, 0);
  EXPECT_GT(saw_b, 0);
  std::printf("kill test: %d kills, file was the first image %d times, the second %d times; "
              "%zu temporaries left by killed saves\n",
              kills, saw_a, saw_b, temporaries);
  lfd_dataset* loaded = nullptr;
  EXPECT_LFD_OK(lfd_dataset_load(target.c_str(), &loaded));
  lfd_dataset_destroy(loaded);
  lfd_dataset_destroy(a);
  lfd_dataset_destroy(b);
}

}  // namespace
