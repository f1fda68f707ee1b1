// Small text helpers shared by config parsing, spec parsing and learners.
#ifndef LFD_SDK_CORE_TEXT_H_
#define LFD_SDK_CORE_TEXT_H_

#include <string>
#include <vector>

namespace lfd {

// Every part of `text` between `sep` characters, empty ones included
// ("a,,b" -> a, "", b; "" -> one empty part).
std::vector<std::string> split(const std::string& text, char sep);
// The non-empty parts ("a,,b," -> a, b; "" -> none).
std::vector<std::string> split_nonempty(const std::string& text, char sep);
// `text` without leading and trailing spaces and tabs.
std::string trim(const std::string& text);
// "an" before a noun that starts with a vowel letter ("an env", "an
// unknown file"), else "a" ("a dataset"), for messages that name a kind.
const char* indefinite_article(const char* noun);

}  // namespace lfd

#endif  // LFD_SDK_CORE_TEXT_H_
