#include "env/adapter_loader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "core/error.h"

namespace lfd {
namespace {

// The loader through real libraries is tested in tests/capi/adapter_loader_test.cc.

TEST(AdapterLoaderTest, SearchesLfdAdapterPathFirstThenItsOwnDirectory) {
  setenv("LFD_ADAPTER_PATH", "/a::/b", 1);
  const std::vector<std::string> dirs = adapter_search_dirs();
  ASSERT_GE(dirs.size(), 3u);
  EXPECT_EQ(dirs[0], "/a");  // empty entries are skipped
  EXPECT_EQ(dirs[1], "/b");
  EXPECT_NE(dirs.back().find('/'), std::string::npos);  // this binary's directory
  unsetenv("LFD_ADAPTER_PATH");
  EXPECT_EQ(adapter_search_dirs().size(), 1u);
}

TEST(AdapterLoaderTest, FindsInstalledAdaptersByFileName) {
  char tmpl[] = "/tmp/lfd_loader_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  for (const char* f : {"liblfd_alpha.so", "liblfd_beta.so.1", "liblfd_Bad.so", "libother.so",
                        "liblfd_gamma.so.2"})
    std::ofstream(dir + "/" + f) << "not a library";
  setenv("LFD_ADAPTER_PATH", dir.c_str(), 1);
  const std::vector<std::string> found = installed_adapter_prefixes();
  EXPECT_EQ(found, (std::vector<std::string>{"alpha", "beta"}));
  // A file that is not a shared library is refused with the loader's words.
  try {
    load_adapter("alpha");
    ADD_FAILURE() << "loaded a text file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), LFD_E_UNSUPPORTED);
    EXPECT_NE(std::string(e.what()).find("could not be loaded"), std::string::npos) << e.what();
  }
  unsetenv("LFD_ADAPTER_PATH");
  std::system(("rm -rf '" + dir + "'").c_str());
}

}  // namespace
}  // namespace lfd
