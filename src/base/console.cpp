#include "base/console.hpp"

#include <petscsys.h>

#include <cstdarg>
#include <cstdio>
#include <vector>

namespace icepd {

namespace {
std::string g_prefix;
bool g_line_start = true;
PetscErrorCode (*g_plain)(FILE *, const char[], va_list) = nullptr;

PetscErrorCode prefixed(FILE *fd, const char fmt[], va_list ap) {
  va_list aq;
  va_copy(aq, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, aq);
  va_end(aq);
  if (n < 0)
    return 0;
  std::vector<char> buf((size_t)n + 1);
  std::vsnprintf(buf.data(), buf.size(), fmt, ap);
  for (int i = 0; i < n; ++i) {
    if (g_line_start && !g_prefix.empty())
      std::fputs(g_prefix.c_str(), fd);
    std::fputc(buf[i], fd);
    g_line_start = buf[i] == '\n';
  }
  std::fflush(fd);
  return 0;
}
} // namespace

void console_prefix(const std::string &prefix) {
  if (!g_plain)
    g_plain = PetscVFPrintf;
  g_prefix = prefix;
  g_line_start = true;
  PetscVFPrintf = prefix.empty() ? g_plain : prefixed;
}

} // namespace icepd
