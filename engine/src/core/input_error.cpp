#include "mcb/core/input_error.h"

#include <cstdio>

namespace mcb {

std::string Describe(const InputError& e) {
  if (e.where.empty()) return e.message;
  return e.where + ": " + e.message;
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
