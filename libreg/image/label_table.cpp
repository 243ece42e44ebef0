#include "image/label_table.h"

#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"

namespace brainshift {

std::map<Label, std::string> readColourTable(const std::filesystem::path& path) {
  requireInputFile(path, "colour table");
  std::ifstream in(path);
  if (!in) throw InputError("cannot open colour table " + path.string());
  std::map<Label, std::string> names;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    long value = -1;
    std::string name;
    const std::string where = path.string() + " line " + std::to_string(number);
    if (!(fields >> value >> name)) throw InputError(where + ": expected 'value name R G B A', found '" + line + "'");
    if (value < 0 || value > 65535) throw InputError(where + ": label value " + std::to_string(value) + " is not in 0..65535");
    if (!names.emplace(static_cast<Label>(value), name).second)
      throw InputError(where + ": label value " + std::to_string(value) + " is listed twice");
  }
  if (names.empty()) throw InputError(path.string() + ": the colour table has no entry");
  return names;
}

}  // namespace brainshift
