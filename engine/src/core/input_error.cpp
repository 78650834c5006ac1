#include "mcb/core/input_error.h"

#include "mcb/core/file_error.h"

#include <cstdio>

namespace mcb {

std::string Describe(const InputError& e) {
  if (e.where.empty()) return e.message;
  return e.where + ": " + e.message;
}

InputError AtFieldNamingFile(InputError e, std::string_view pointer) {
  if (!e.where.empty() && e.where.front() == '/') return e;
  if (!e.where.empty()) e.message = e.where + ": " + e.message;
  e.where = std::string(pointer);
  return e;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void AssertFailed(const char* expr, const char* file, int line, const char* msg) {
  std::fprintf(stderr, "mcbench: internal error at %s:%d: %s (%s)\n", file, line, msg, expr);
  std::abort();
}

}  // namespace mcb
