// Loads and saves on files that are not regular (issue 18, findings 2 and 3),
// through the C API: every loader refuses a FIFO at once with LFD_E_IO, and a
// save onto one leaves it a FIFO.
#include <sys/stat.h>

#include <cerrno>
#include <cstring>

#include "capi_test_util.h"

namespace {

bool is_fifo(const std::string& path) {
  struct stat st {};
  return ::lstat(path.c_str(), &st) == 0 && S_ISFIFO(st.st_mode);
}

TEST(SpecialFiles, EveryLoaderRefusesAFifoAtOnceAndSavesLeaveItAlone) {
  lfd_test::TempDir dir;
  const std::string fifo = dir.file("pipe");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);

  lfd_dataset* ds = nullptr;
  EXPECT_LFD_ERR(lfd_dataset_load(fifo.c_str(), &ds), LFD_E_IO, "a FIFO");
  EXPECT_EQ(ds, nullptr);
  lfd_policy* p = nullptr;
  EXPECT_LFD_ERR(lfd_policy_load(fifo.c_str(), &p), LFD_E_IO, "a FIFO");
  lfd_learner* l = nullptr;
  EXPECT_LFD_ERR(lfd_learner_load_checkpoint(fifo.c_str(), &l), LFD_E_IO, "a FIFO");

  ASSERT_LFD_OK(lfd_dataset_create(2, 1, &ds));
  EXPECT_LFD_ERR(lfd_dataset_save(ds, fifo.c_str()), LFD_E_IO, "regular files only");
  EXPECT_TRUE(is_fifo(fifo));
  EXPECT_LFD_OK(lfd_dataset_destroy(ds));
}

}  // namespace
