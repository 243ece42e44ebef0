// libFuzzer harness: the text tables users write by hand, each input read as both — a
// node-displacement file (readNodeDisplacements, `id ux uy uz` lines) and a colour table
// (readColourTable, Slicer .ctbl / FreeSurfer LUT lines).
#include <cmath>
#include <cstdint>
#include <set>

#include "core/node_selection.h"
#include "fuzz_input.h"
#include "image/label_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace brainshift;
  const fuzz::InputFile nodes(data, size, ".txt");
  fuzz::expectReadOrInputError(
      [&] {
        constexpr int nodeCount = 1000;
        const NodeDisplacements nd = readNodeDisplacements(nodes.path(), nodeCount);
        if (nd.u.cols() != static_cast<Eigen::Index>(nd.ids.size())) fuzz::finding("ids and displacements differ in count");
        if (!nd.u.allFinite()) fuzz::finding("non-finite displacement accepted");
        std::set<int> seen;
        for (int id : nd.ids) {
          if (id < 0 || id >= nodeCount) fuzz::finding("node id out of range accepted");
          if (!seen.insert(id).second) fuzz::finding("duplicate node id accepted");
        }
      },
      nodes.path().string());
  const fuzz::InputFile table(data, size, ".ctbl");
  fuzz::expectReadOrInputError(
      [&] {
        const auto names = readColourTable(table.path());
        if (names.empty()) fuzz::finding("empty colour table accepted");
        for (const auto& [value, name] : names)
          if (name.empty()) fuzz::finding("label without a name accepted");
      },
      table.path().string());
  return 0;
}
