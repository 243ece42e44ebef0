#pragma once
// A number as text in a printf format, for the benchmarks' tables and labels.
#include <cstdio>
#include <string>

namespace brainshift::bench {

/// `v` printed with `printfFormat` (one double conversion, e.g. "%.2f"); "%g" by default.
inline std::string formatNumber(double v, const char* printfFormat = "%g") {
  char b[64];
  std::snprintf(b, sizeof b, printfFormat, v);
  return b;
}

}  // namespace brainshift::bench
