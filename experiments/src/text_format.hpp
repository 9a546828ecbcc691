// printf-style formatting into a string, for the commands' reports (which write to the stream
// their caller passes, never to the process's stdout themselves).
#pragma once

#include <cstdarg>
#include <cstdio>
#include <string>

namespace passivearm::experiments {

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
inline std::string
Format(const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list copy;
  va_copy(copy, args);
  const int size = std::vsnprintf(nullptr, 0, format, copy);
  va_end(copy);
  std::string out(size > 0 ? static_cast<size_t>(size) : 0, '\0');
  if (size > 0) std::vsnprintf(out.data(), out.size() + 1, format, args);
  va_end(args);
  return out;
}

}  // namespace passivearm::experiments
