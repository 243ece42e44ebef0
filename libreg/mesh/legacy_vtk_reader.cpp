#include "mesh/legacy_vtk_reader.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>

#include "core/error.h"

namespace brainshift {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return s;
}

// A word of the file as a message shows it: at most 40 bytes, other than printable ASCII as \xHH.
std::string shown(const std::string& w) {
  std::string out;
  for (unsigned char ch : w.substr(0, 40)) {
    if (ch >= 0x20 && ch < 0x7f) {
      out += char(ch);
    } else {
      static const char* hex = "0123456789abcdef";
      out += std::string("\\x") + hex[ch >> 4] + hex[ch & 15];
    }
  }
  return out;
}

// Bytes per value of a legacy data type, 0 for a type this reader does not take.
int typeSize(const std::string& type) {
  static const std::pair<const char*, int> sizes[] = {
      {"float", 4}, {"double", 8}, {"char", 1}, {"unsigned_char", 1}, {"short", 2}, {"unsigned_short", 2},
      {"int", 4}, {"unsigned_int", 4}, {"long", 8}, {"unsigned_long", 8}, {"vtktypeint32", 4},
      {"vtktypeuint32", 4}, {"vtktypeint64", 8}, {"vtktypeuint64", 8}, {"vtkidtype", 8}};
  for (const auto& [name, size] : sizes)
    if (type == name) return size;
  return 0;
}

// The file's bytes with a read position; every failure names the file and what was read.
class Cursor {
 public:
  Cursor(const std::filesystem::path& path, bool& ok) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    ok = static_cast<bool>(in);
    bytes_.assign(std::istreambuf_iterator<char>(in), {});
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_.string() + ": legacy VTK file: " + what);
  }

  // The next line without its end of line ("" at the end of the file).
  std::string line() {
    const std::size_t end = std::min(bytes_.find('\n', pos_), bytes_.size());
    std::string l = bytes_.substr(pos_, end - pos_);
    pos_ = std::min(end + 1, bytes_.size());
    if (!l.empty() && l.back() == '\r') l.pop_back();
    return l;
  }

  // The next whitespace-delimited word ("" at the end of the file).
  std::string word() {
    while (pos_ < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    const std::size_t start = pos_;
    while (pos_ < bytes_.size() && !std::isspace(static_cast<unsigned char>(bytes_[pos_]))) ++pos_;
    return bytes_.substr(start, pos_ - start);
  }

  std::string peekWord() {
    const std::size_t saved = pos_;
    std::string w = word();
    pos_ = saved;
    return w;
  }

  // A count in a section header: a whole number in [0, limit].
  std::int64_t count(const std::string& what, std::int64_t limit) {
    const std::string w = word();
    const std::int64_t n = wholeNumber(w, what);
    if (n < 0 || n > limit)
      fail(what + " " + w + " is negative or larger than the file can hold (" + std::to_string(limit) + ")");
    return n;
  }

  std::int64_t wholeNumber(const std::string& w, const std::string& what) const {
    if (w.empty()) fail(what + ": the file ends where a number was expected");
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(w.c_str(), &end, 10);
    if (*end != '\0' || errno == ERANGE) fail(what + ": '" + shown(w) + "' is not a whole number");
    return v;
  }

  // After a binary section's header words: its data start after the end of that line.
  void skipToNextLine() {
    const std::size_t end = bytes_.find('\n', pos_);
    pos_ = end == std::string::npos ? bytes_.size() : end + 1;
  }

  std::size_t remaining() const { return bytes_.size() - pos_; }

  // `n` values of `type` as doubles (ASCII words or big-endian binary).
  std::vector<double> reals(std::int64_t n, const std::string& type, bool binary, const std::string& what) {
    std::vector<double> out;
    values(n, type, binary, what, [&](const std::string& w) {
      char* end = nullptr;
      const double v = std::strtod(w.c_str(), &end);
      if (w.empty() || *end != '\0') fail(what + ": '" + shown(w) + "' is not a number");
      out.push_back(v);
    }, [&](const unsigned char* b) { out.push_back(decode(b, type)); });
    return out;
  }

  // `n` whole numbers of an integer `type` (ASCII words or big-endian binary).
  std::vector<std::int64_t> integers(std::int64_t n, const std::string& type, bool binary, const std::string& what) {
    if (type == "float" || type == "double") fail(what + ": ids of type " + type + " (whole numbers expected)");
    std::vector<std::int64_t> out;
    values(n, type, binary, what, [&](const std::string& w) { out.push_back(wholeNumber(w, what)); },
           [&](const unsigned char* b) {
             const double v = decode(b, type);
             if (!(std::abs(v) < 0x1p62)) fail(what + ": an id beyond 2^62");
             out.push_back(static_cast<std::int64_t>(v));
           });
    return out;
  }

 private:
  template <class Word, class Binary>
  void values(std::int64_t n, const std::string& type, bool binary, const std::string& what, Word&& onWord,
              Binary&& onBinary) {
    const int size = typeSize(type);
    if (size == 0) fail(what + ": data type '" + shown(type) + "' is not supported");
    // Each ASCII value takes at least two bytes (digit and separator), each binary one `size`.
    const std::size_t room = binary ? remaining() / std::size_t(size) : (remaining() + 1) / 2;
    if (n < 0 || std::uint64_t(n) > room)
      fail(what + ": " + std::to_string(n) + " values announced, the file has room for " + std::to_string(room));
    if (binary) {
      skipToNextLine();
      if (std::uint64_t(n) * std::uint64_t(size) > remaining())
        fail(what + ": binary data cut short (" + std::to_string(n) + " values of " + std::to_string(size) +
             " bytes announced)");
      for (std::int64_t i = 0; i < n; ++i, pos_ += std::size_t(size))
        onBinary(reinterpret_cast<const unsigned char*>(bytes_.data() + pos_));
    } else {
      for (std::int64_t i = 0; i < n; ++i) {
        const std::string w = word();
        if (w.empty())
          fail(what + ": the file ends after " + std::to_string(i) + " of " + std::to_string(n) + " values");
        onWord(w);
      }
    }
  }

  // One big-endian binary value of `type` as a double.
  static double decode(const unsigned char* b, const std::string& type) {
    const int size = typeSize(type);
    std::uint64_t bits = 0;
    for (int k = 0; k < size; ++k) bits = (bits << 8) | b[k];
    const bool isSigned = type.find("unsigned") == std::string::npos && type.find("uint") == std::string::npos;
    if (type == "float") {
      float f;
      const auto u = static_cast<std::uint32_t>(bits);
      std::memcpy(&f, &u, 4);
      return f;
    }
    if (type == "double") {
      double d;
      std::memcpy(&d, &bits, 8);
      return d;
    }
    if (isSigned && size < 8 && (bits >> (8 * size - 1)))
      return static_cast<double>(static_cast<std::int64_t>(bits) - (std::int64_t(1) << (8 * size)));
    return isSigned ? static_cast<double>(static_cast<std::int64_t>(bits)) : static_cast<double>(bits);
  }

  std::filesystem::path path_;
  std::string bytes_;
  std::size_t pos_ = 0;
};

// VERTICES / LINES / POLYGONS / TRIANGLE_STRIPS: `cells` cells, as npts-prefixed ids (file
// versions < 5) or as OFFSETS and CONNECTIVITY arrays (5.x).
std::vector<std::vector<std::int64_t>> readCells(Cursor& c, const std::string& section, bool binary, int major) {
  const std::int64_t limit = std::numeric_limits<std::int32_t>::max();
  const std::int64_t a = c.count(section + " cell count", limit), b = c.count(section + " size", limit);
  std::vector<std::vector<std::int64_t>> cells;
  if (major >= 5) {  // a = number of offsets (cells + 1), b = connectivity length
    if (lower(c.word()) != "offsets") c.fail(section + ": OFFSETS expected (file version 5)");
    const std::vector<std::int64_t> offsets = c.integers(a, lower(c.word()), binary, section + " OFFSETS");
    if (lower(c.word()) != "connectivity") c.fail(section + ": CONNECTIVITY expected after OFFSETS");
    const std::vector<std::int64_t> ids = c.integers(b, lower(c.word()), binary, section + " CONNECTIVITY");
    if (a == 0) return cells;
    if (offsets.front() != 0 || offsets.back() != b)
      c.fail(section + ": OFFSETS must run from 0 to the CONNECTIVITY length " + std::to_string(b));
    for (std::int64_t i = 0; i + 1 < a; ++i) {
      if (offsets[i + 1] < offsets[i]) c.fail(section + ": OFFSETS decrease at cell " + std::to_string(i));
      cells.emplace_back(ids.begin() + offsets[i], ids.begin() + offsets[i + 1]);
    }
    return cells;
  }
  const std::vector<std::int64_t> data = c.integers(b, binary ? "int" : "vtktypeint64", binary, section);
  std::size_t at = 0;
  for (std::int64_t i = 0; i < a; ++i) {
    if (at >= data.size() || data[at] < 0 || std::uint64_t(data[at]) > data.size() - at - 1)
      c.fail(section + ": cell " + std::to_string(i) + " runs past the section's " + std::to_string(b) + " values");
    const auto n = static_cast<std::size_t>(data[at]);
    cells.emplace_back(data.begin() + std::ptrdiff_t(at + 1), data.begin() + std::ptrdiff_t(at + 1 + n));
    at += n + 1;
  }
  if (at != data.size())
    c.fail(section + ": " + std::to_string(a) + " cells use " + std::to_string(at) + " of the section's " +
           std::to_string(b) + " values");
  return cells;
}

// A METADATA block (VTK ≥ 8 writes one after arrays): text lines up to an empty line.
void skipMetadata(Cursor& c) {
  c.line();  // the rest of the METADATA line
  while (c.remaining() > 0 && !c.line().empty()) {
  }
}

// FIELD name n: n arrays "name components tuples type" + values, skipped.
void skipField(Cursor& c, bool binary) {
  c.word();  // the field's name
  const std::int64_t arrays = c.count("FIELD array count", 1 << 20);
  for (std::int64_t i = 0; i < arrays; ++i) {
    const std::string name = c.word();
    if (name.empty()) c.fail("FIELD: the file ends before array " + std::to_string(i));
    const std::int64_t limit = std::numeric_limits<std::int32_t>::max();
    const std::int64_t comps = c.count("FIELD array " + name + " components", limit);
    const std::int64_t tuples = c.count("FIELD array " + name + " tuples", limit);
    c.reals(comps * tuples, lower(c.word()), binary, "FIELD array " + name);
    if (lower(c.peekWord()) == "metadata") {
      c.word();
      skipMetadata(c);
    }
  }
}

}  // namespace

LegacyPolyData readLegacyVtkPolyData(const std::filesystem::path& path) {
  bool opened = false;
  Cursor c(path, opened);
  if (!opened) throw InputError("surface file cannot be opened: " + path.string());
  const std::string magic = c.line();
  const std::string prefix = "# vtk DataFile Version ";
  if (magic.compare(0, prefix.size(), prefix) != 0) c.fail("the first line is not '" + prefix + "X.Y'");
  const int major = std::atoi(magic.c_str() + prefix.size());
  LegacyPolyData pd;
  pd.title = c.line();
  const std::string encoding = lower(c.word());
  if (encoding != "ascii" && encoding != "binary") c.fail("the third line must be ASCII or BINARY");
  const bool binary = encoding == "binary";
  if (lower(c.word()) != "dataset") c.fail("DATASET expected after " + encoding);
  const std::string kind = c.word();
  if (lower(kind) != "polydata") c.fail("the dataset is " + shown(kind) + ", not POLYDATA (a surface)");
  bool hasPoints = false;
  for (std::string section = lower(c.word()); !section.empty(); section = lower(c.word())) {
    if (section == "points") {
      if (hasPoints) c.fail("POINTS given twice");
      const std::int64_t n = c.count("POINTS count", std::numeric_limits<std::int32_t>::max());
      pd.points = c.reals(3 * n, lower(c.word()), binary, "POINTS");
      hasPoints = true;
    } else if (section == "polygons") {
      auto cells = readCells(c, "POLYGONS", binary, major);
      pd.polygons.insert(pd.polygons.end(), cells.begin(), cells.end());
    } else if (section == "triangle_strips") {
      auto cells = readCells(c, "TRIANGLE_STRIPS", binary, major);
      pd.strips.insert(pd.strips.end(), cells.begin(), cells.end());
    } else if (section == "vertices" || section == "lines") {
      readCells(c, section == "lines" ? "LINES" : "VERTICES", binary, major);
    } else if (section == "metadata") {
      skipMetadata(c);
    } else if (section == "field") {
      skipField(c, binary);
    } else if (section == "point_data" || section == "cell_data") {
      break;  // attributes: not part of the surface's geometry
    } else {
      c.fail("unsupported section '" + shown(section) + "' (a surface has POINTS and POLYGONS)");
    }
  }
  if (!hasPoints) c.fail("no POINTS section");
  return pd;
}

}  // namespace brainshift
