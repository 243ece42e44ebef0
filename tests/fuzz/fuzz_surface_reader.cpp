// libFuzzer harness: surface files (.vtp XML, legacy .vtk, ASCII and binary .stl) through
// readSurface. The format is chosen from the bytes as a user's file extension would name it.
#include <cmath>
#include <cstdint>

#include "fuzz_input.h"
#include "mesh/surface_io.h"

namespace {

std::string extensionFor(const uint8_t* data, size_t size) {
  using brainshift::fuzz::startsWith;
  if (startsWith(data, size, "<")) return ".vtp";
  if (startsWith(data, size, "# vtk")) return ".vtk";
  return ".stl";
}

void checkSurface(const brainshift::TriangleSurface& s) {
  using brainshift::fuzz::finding;
  if (s.F.cols() == 0) finding("a surface without triangles accepted");
  if (!s.V.allFinite()) finding("non-finite vertex accepted");
  if (s.F.size() > 0 && (s.F.minCoeff() < 0 || s.F.maxCoeff() >= s.V.cols()))
    finding("triangle index outside the vertex range");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace brainshift;
  const fuzz::InputFile file(data, size, extensionFor(data, size));
  fuzz::expectReadOrInputError([&] { checkSurface(readSurface(file.path())); }, file.path().string());
  return 0;
}
