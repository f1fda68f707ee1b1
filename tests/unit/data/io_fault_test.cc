// I/O-failure injection (issue 18): every step of a save (creating the
// temporary, write, fsync, close, rename) failing with ENOSPC or EIO, for
// every file kind, leaves the old file byte-identical and no temporary, and
// the message names the step; EINTR and short writes and reads change
// nothing; a failing open or read of a load is LFD_E_IO naming the file.
#include <gtest/gtest.h>

#include <cerrno>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "data/atomic_file.h"
#include "data/checkpoint_io.h"
#include "data/dataset_io.h"
#include "data/policy_io.h"
#include "data_test_util.h"

namespace lfd {
namespace {

using test::expect_error;
using test::list_dir;
using test::TempDir;
using testing::IoStep;

struct FaultsOff {
  ~FaultsOff() { testing::clear_io_faults(); }
};

// One file kind: how to save an old and a new version, and load one back.
struct Kind {
  const char* name;
  std::function<void(const std::string&, bool fresh)> save;
  std::function<void(const std::string&)> load;
};

std::vector<Kind> kinds() {
  LearnerState st;
  st.algorithm = "bc";
  st.config = {{"hidden", "8"}};
  st.networks = test::make_policy().networks;
  st.u64s["step"] = {7};
  LearnerState st2 = st;
  st2.u64s["step"] = {8};
  PolicySnapshot p1 = test::make_policy(), p2 = test::make_policy();
  p2.metadata["note"] = "the new one";
  return {
      {"dataset",
       [](const std::string& path, bool fresh) {
         save_dataset(test::make_dataset(fresh ? 5 : 2), path);
       },
       [](const std::string& path) { load_dataset(path); }},
      {"policy", [=](const std::string& path, bool fresh) { save_policy(fresh ? p2 : p1, path); },
       [](const std::string& path) { load_policy(path); }},
      {"checkpoint",
       [=](const std::string& path, bool fresh) { save_checkpoint(fresh ? st2 : st, path); },
       [](const std::string& path) { load_checkpoint(path); }},
  };
}

struct StepCase {
  IoStep step;
  const char* words;  // what the message says
};

TEST(IoFaults, EveryFailingSaveStepKeepsTheOldFileAndLeavesNoTemporary) {
  FaultsOff off;
  int injected = 0;
  for (const Kind& k : kinds()) {
    SCOPED_TRACE(k.name);
    TempDir dir;
    const std::string path = dir.file(std::string("f.") + k.name);
    k.save(path, false);
    const std::vector<uint8_t> old = read_file(path);
    for (const StepCase& c : {StepCase{IoStep::kOpenTemp, "cannot create a temporary file"},
                              StepCase{IoStep::kWrite, "(write failed)"},
                              StepCase{IoStep::kFsync, "(fsync failed)"},
                              StepCase{IoStep::kClose, "(close failed)"},
                              StepCase{IoStep::kRename, "(rename failed)"}}) {
      for (int err : {ENOSPC, EIO}) {
        testing::set_io_fault(c.step, err);
        ++injected;
        expect_error(LFD_E_IO, c.words, [&] { k.save(path, true); });
        testing::clear_io_faults();
        EXPECT_EQ(read_file(path), old) << c.words << " errno " << err;
        EXPECT_EQ(list_dir(dir.path()), std::vector<std::string>{std::string("f.") + k.name})
            << c.words;
      }
    }
    // The directory's fsync comes after the rename: the new file is in place
    // and the error says the rename may not be durable.
    testing::set_io_fault(IoStep::kDirFsync, EIO);
    ++injected;
    expect_error(LFD_E_IO, "could not fsync directory", [&] { k.save(path, true); });
    EXPECT_NE(read_file(path), old);
    EXPECT_NO_THROW(k.load(path));
    k.save(path, false);
    ASSERT_EQ(read_file(path), old);
  }
  std::printf("I/O faults injected into saves: %d\n", injected);
}

TEST(IoFaults, InterruptedAndShortWritesAndReadsChangeNothing) {
  FaultsOff off;
  for (const Kind& k : kinds()) {
    SCOPED_TRACE(k.name);
    TempDir dir;
    const std::string plain = dir.file("plain"), path = dir.file("f");
    k.save(plain, true);
    for (IoStep s : {IoStep::kWrite, IoStep::kFsync}) {
      testing::set_io_fault(s, EINTR);
      EXPECT_NO_THROW(k.save(path, true));
      EXPECT_EQ(read_file(path), read_file(plain));
    }
    testing::set_short_io(7);
    EXPECT_NO_THROW(k.save(path, true));
    EXPECT_NO_THROW(k.load(path));
    testing::set_io_fault(IoStep::kRead, EINTR);
    EXPECT_EQ(read_file(path), read_file(plain));
    testing::clear_io_faults();
    EXPECT_EQ(read_file(path), read_file(plain));
  }
}

TEST(IoFaults, FailingLoadsAreIoErrorsNamingTheFile) {
  FaultsOff off;
  for (const Kind& k : kinds()) {
    SCOPED_TRACE(k.name);
    TempDir dir;
    const std::string path = dir.file("f");
    k.save(path, false);
    testing::set_io_fault(IoStep::kOpenRead, EACCES);
    expect_error(LFD_E_IO, "cannot open '" + path + "': Permission denied", [&] { k.load(path); });
    testing::set_io_fault(IoStep::kRead, EIO);
    expect_error(LFD_E_IO, "cannot read '" + path + "': Input/output error",
                 [&] { k.load(path); });
    testing::clear_io_faults();
    EXPECT_NO_THROW(k.load(path));
  }
}

}  // namespace
}  // namespace lfd
