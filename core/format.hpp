#pragma once
// printf formatting into a std::string, for the summaries and reports whose layout is fixed
// ("%.3f m"): one call instead of a buffer, a snprintf and an append at every line.

#include <cstdarg>
#include <cstdio>
#include <string>

namespace georeg {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string format(const char* fmt, ...) {
  va_list args;
  va_start(args, fmt);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, fmt, args);
  va_end(args);
  std::string out(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(out.data(), out.size() + 1, fmt, again);
  va_end(again);
  return out;
}

}  // namespace georeg
