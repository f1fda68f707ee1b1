#include "core/text.h"

namespace lfd {

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> parts;
  size_t i = 0;
  for (;;) {
    const size_t j = text.find(sep, i);
    if (j == std::string::npos) {
      parts.push_back(text.substr(i));
      return parts;
    }
    parts.push_back(text.substr(i, j - i));
    i = j + 1;
  }
}

std::vector<std::string> split_nonempty(const std::string& text, char sep) {
  std::vector<std::string> parts;
  for (std::string& p : split(text, sep))
    if (!p.empty()) parts.push_back(std::move(p));
  return parts;
}

std::string trim(const std::string& text) {
  const size_t a = text.find_first_not_of(" \t");
  if (a == std::string::npos) return std::string();
  const size_t b = text.find_last_not_of(" \t");
  return text.substr(a, b - a + 1);
}

const char* indefinite_article(const char* noun) {
  switch (noun == nullptr ? '\0' : noun[0]) {
    case 'a': case 'e': case 'i': case 'o': case 'u':
    case 'A': case 'E': case 'I': case 'O': case 'U':
      return "an";
    default:
      return "a";
  }
}

}  // namespace lfd
