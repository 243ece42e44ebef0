// libFuzzer harness: Slicer point lists (.mrk.json, legacy .fcsv) through readPointList.
#include <cstdint>

#include "fuzz_input.h"
#include "report/markups_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace brainshift;
  const fuzz::InputFile file(data, size, fuzz::startsWith(data, size, "{") ? ".mrk.json" : ".fcsv");
  fuzz::expectReadOrInputError(
      [&] {
        for (const auto& p : readPointList(file.path()).points)
          if (!p.lps.allFinite()) fuzz::finding("non-finite point accepted");
      },
      file.path().string());
  return 0;
}
