// Text parsing shared by the adapters' option reader and their mapping texts:
// whole-string numbers, and a mapping text split into numbered token lines.
#ifndef LFD_ADAPTERS_COMMON_ADAPTER_TEXT_H_
#define LFD_ADAPTERS_COMMON_ADAPTER_TEXT_H_

#include <string>
#include <vector>

namespace lfd_adapter {

// The whole of s as a finite number (no trailing characters, no overflow).
bool parse_finite(const std::string& s, double* out);
// The whole of s as a base-10 integer (no trailing characters, no overflow).
bool parse_long(const std::string& s, long* out);

// A non-blank line of a mapping text: its 1-based number and its
// whitespace-separated tokens, with everything from '#' on removed.
struct TextLine {
  int number = 0;
  std::vector<std::string> tokens;
};
std::vector<TextLine> split_lines(const std::string& text);

}  // namespace lfd_adapter

#endif  // LFD_ADAPTERS_COMMON_ADAPTER_TEXT_H_
