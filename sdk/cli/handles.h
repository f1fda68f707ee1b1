// Owning wrappers around lfd handles and the error type of the CLI.
//
// The CLI is a host like any other: it sees only include/lfd/lfd.h. Every lfd
// call goes through check(), which turns a failed status into a Failure that
// main() prints as "lfd: error: LFD_E_...: <message>" and exits with 1.
#ifndef LFD_SDK_CLI_HANDLES_H_
#define LFD_SDK_CLI_HANDLES_H_

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lfd/lfd.h"

namespace lfd::cli {

// An lfd call (or a CLI check that mirrors one) failed; exit status 1.
class Failure : public std::runtime_error {
 public:
  Failure(lfd_status status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  lfd_status status() const { return status_; }

 private:
  lfd_status status_;
};

// The command line itself is wrong in a way the parser cannot see; exit 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws a Failure carrying lfd_last_error() (copied at once: the string is
// only valid until the next lfd call) when status is not LFD_OK.
void check(lfd_status status);

template <typename T, lfd_status (*Destroy)(T*)>
struct Destroyer {
  void operator()(T* handle) const { Destroy(handle); }
};

using Config = std::unique_ptr<lfd_config, Destroyer<lfd_config, lfd_config_destroy>>;
using Dataset = std::unique_ptr<lfd_dataset, Destroyer<lfd_dataset, lfd_dataset_destroy>>;
using Env = std::unique_ptr<lfd_env, Destroyer<lfd_env, lfd_env_destroy>>;
using Learner = std::unique_ptr<lfd_learner, Destroyer<lfd_learner, lfd_learner_destroy>>;
using Policy = std::unique_ptr<lfd_policy, Destroyer<lfd_policy, lfd_policy_destroy>>;

Env make_env(const std::string& spec);
struct lfd_env_info env_info(lfd_env* env);
struct lfd_dataset_info dataset_info(const lfd_dataset* ds);
struct lfd_policy_info policy_info(const lfd_policy* policy);

// An empty dataset whose spaces match env's (box or discrete).
Dataset make_dataset_for(lfd_env* env);
Dataset load_dataset(const std::string& path);
Policy load_policy(const std::string& path);

// Reads a string from a call that copies like lfd_config_get (retrying once
// with the length it reports when the buffer is too small); nullopt when it
// answers LFD_E_NOT_FOUND. `what` names the value in the error.
std::optional<std::string> read_string(
    const std::function<lfd_status(char*, size_t, size_t*)>& read, const std::string& what);

// Metadata value of `key`, or nullopt when the key is not set.
std::optional<std::string> dataset_metadata(const lfd_dataset* ds, const std::string& key);
std::optional<std::string> policy_metadata(const lfd_policy* policy, const std::string& key);

// The non-empty pieces of text between separators.
std::vector<std::string> split(const std::string& text, char sep);
// Every task spec lfd_env_list names: built-in tasks and those of each
// adapter library found.
std::vector<std::string> task_specs();

// Parses "key=value" items into a config (nullptr when items is empty).
// A missing '=' is a UsageError.
Config make_config(const std::vector<std::string>& items);

}  // namespace lfd::cli

#endif  // LFD_SDK_CLI_HANDLES_H_
