#pragma once
// The one way an error message quotes user text (a name, a value, a damaged record): at most a
// short excerpt, on one line, so a huge or multi-line input never floods the message.

#include <cstddef>
#include <cstdio>
#include <string>

namespace smctune {

/// Default length of a quoted excerpt, in bytes.
inline constexpr std::size_t kExcerptBytes = 60;

/// s itself when it is at most max bytes, else its first max bytes (not cutting a UTF-8
/// character) followed by "..."; control characters are written as \xNN (a newline as \n), so
/// the excerpt stays on one line.
inline std::string Excerpt(const std::string& s, std::size_t max = kExcerptBytes) {
  std::size_t n = s.size();
  if (n > max) {
    n = max;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80) --n;
  }
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c < 0x20 || c == 0x7F) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (n < s.size()) out += "...";
  return out;
}

}  // namespace smctune
