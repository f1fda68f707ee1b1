// Owning wrappers around lfd handles and the error type of the CLI.
//
// The CLI is a host like any other: it sees only the public headers
// (include/lfd/lfd.h and its C++ face lfd.hpp). Every lfd call goes through
// check(), which turns a failed status into a Failure that main() prints as
// "lfd: error: LFD_E_...: <message>" and exits with 1.
#ifndef LFD_SDK_CLI_HANDLES_H_
#define LFD_SDK_CLI_HANDLES_H_

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lfd/lfd.hpp"

namespace lfd::cli {

// An lfd call (or a CLI check that mirrors one) failed; exit status 1. The
// handles, errors and string helpers are lfd.hpp's, like any C++ host's.
using Failure = lfd::cpp::Error;
using lfd::cpp::check;
using Config = lfd::cpp::Config;
using Dataset = lfd::cpp::Dataset;
using Env = lfd::cpp::Env;
using Learner = lfd::cpp::Learner;
using Policy = lfd::cpp::Policy;

// The command line itself is wrong in a way the parser cannot see; exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Env make_env(const std::string& spec);
struct lfd_env_info env_info(lfd_env* env);
struct lfd_dataset_info dataset_info(const lfd_dataset* ds);
struct lfd_policy_info policy_info(const lfd_policy* policy);

// An empty dataset whose spaces match env's (box or discrete).
Dataset make_dataset_for(lfd_env* env);
Dataset load_dataset(const std::string& path);
Policy load_policy(const std::string& path);

// Metadata value of `key`, or nullopt when the key is not set.
std::optional<std::string> dataset_metadata(const lfd_dataset* ds, const std::string& key);
std::optional<std::string> policy_metadata(const lfd_policy* policy, const std::string& key);

// The non-empty pieces of text between separators.
std::vector<std::string> split(const std::string& text, char sep);
// Every task spec lfd can create: built-in tasks and those of each adapter
// library found.
std::vector<std::string> task_specs();
// lfd_eval of `episodes` episodes from `seed`, reporting to cb (may be NULL).
lfd_eval_result evaluate(const lfd_policy* policy, lfd_env* env, uint32_t episodes,
                         uint64_t seed, lfd_progress_fn cb, void* user);

// Writes bytes to path (created or replaced); LFD_E_IO naming the path and
// the system's reason.
void write_file(const std::string& path, const std::string& bytes);

// Parses "key=value" items into a config (nullptr when items is empty).
// A missing '=' is a UsageError.
Config make_config(const std::vector<std::string>& items);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_HANDLES_H_
