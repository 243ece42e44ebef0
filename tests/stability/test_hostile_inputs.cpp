// Hostile inputs and faults against the CLI, one table: each case makes its bad input from a
// small synthetic case, runs `brainshift`, and checks the exit code, that the message names the
// input (file, key or option) in one line, and that --out is left as it was. With
// BRAINSHIFT_RELIABILITY_MD=FILE the test also writes the table of what each case got
// (docs/reliability.md is that file: tools/reliability regenerates it).
#include <gtest/gtest.h>
#include <sys/file.h>
#include <fcntl.h>
#include <unistd.h>

#include "../cli/cli_run.h"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_write.h"
#include "image/image_io.h"
#include "mesh/surface_io.h"
#include "stability_fixtures.h"
#include "stability_util.h"

using namespace brainshift;
using namespace brainshift::stability;
namespace fs = std::filesystem;

namespace {

using test::CliRun;
using test::runCli;

void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// One hostile case: what it is, how to make it, what it must get.
struct Case {
  std::string group;                    ///< the issue's heading: what this kind of input used to get
  std::string what;                     ///< the bad input, in words
  std::function<std::string(const fs::path& dir, const fs::path& out)> make;  ///< writes the input, returns CLI args
  int exit;                             ///< expected exit code
  std::vector<std::string> names;       ///< fragments the message must contain (the file, key or option)
};

// The table row of a finished case.
struct Row {
  std::string group, what, command, message, left;
  int exit;
};

// Message lines of a run: non-empty lines of its stdout and stderr.
std::vector<std::string> lines(const std::string& out) {
  std::vector<std::string> v;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);)
    if (l.find_first_not_of(" \t\r") != std::string::npos) v.push_back(l);
  return v;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = 0; (at = s.find(from, at)) != std::string::npos; at += to.size()) s.replace(at, from.size(), to);
  return s;
}

std::string cell(std::string s) { return replaceAll(replaceAll(s, "|", "\\|"), "\n", " "); }

// The synthetic case the bad inputs are made from (2 mm phantom, small shift), made once per
// process: `phantom` takes ~20 s.
const fs::path& syntheticCase() {
  static const fs::path dir = [] {
    const fs::path d = fs::temp_directory_path() / ("brainshift_hostile_case_" + std::to_string(::getpid()));
    fs::remove_all(d);
    const CliRun r = runCli("phantom --out " + d.string() + " --spacing 2 --intraop small --truth-mesh-size 6 --no-contact");
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }();
  return dir;
}

// `register` on the synthetic case with the given replacements (labels, T1, surface) and flags.
std::string registerArgs(const fs::path& out, const std::string& labels, const std::string& t1,
                         const std::string& surface, const std::string& flags = "") {
  const fs::path c = syntheticCase();
  const std::string size = flags.find("--mesh-size-mm") == std::string::npos ? "--mesh-size-mm 8 " : "";
  return "register --quiet --no-figures " + size + "--preop " + (t1.empty() ? (c / "preop_t1.nrrd").string() : t1) +
         " --labels " + (labels.empty() ? (c / "preop_labels.nrrd").string() : labels) + " --intraop-surface " +
         (surface.empty() ? (c / "exposed_cortex.vtp").string() : surface) + " --out " + out.string() + " " + flags;
}

// The case's labelmap written in another format (the bad-file cases start from it).
fs::path labelsAs(const fs::path& dir, const std::string& name) {
  const fs::path p = dir / name;
  writeLabelImage(readLabelImage(syntheticCase() / "preop_labels.nrrd"), p);
  return p;
}

// The case's labelmap as a detached NRRD header whose space directions are `directions`.
fs::path labelsWithDirections(const fs::path& dir, const std::string& name, const std::string& directions) {
  const fs::path p = labelsAs(dir, name);
  std::string h = fileBytes(p);
  const auto at = h.find("space directions:");
  h.replace(at, h.find('\n', at) - at, "space directions: " + directions);
  spit(p, h);
  return p;
}

// The case's evidence surface as a binary STL.
std::string binaryStl(const TriangleSurface& s) {
  std::string b(80, ' ');
  const auto n = static_cast<std::uint32_t>(s.F.cols());
  b.append(reinterpret_cast<const char*>(&n), 4);
  for (Eigen::Index f = 0; f < s.F.cols(); ++f) {
    float v[12] = {0, 0, 0};
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) v[3 + 3 * c + a] = static_cast<float>(s.V(a, s.F(c, f)));
    b.append(reinterpret_cast<const char*>(v), sizeof v);
    b.append(2, '\0');
  }
  return b;
}

// A .vtp (ASCII XML) of a surface, with a reversed copy of every triangle when asked.
std::string vtp(const TriangleSurface& s, bool withReversedCopy = false) {
  std::ostringstream pts, conn, offs;
  pts.precision(17);
  for (Eigen::Index i = 0; i < s.V.cols(); ++i) pts << s.V(0, i) << " " << s.V(1, i) << " " << s.V(2, i) << " ";
  int offset = 0;
  const int copies = withReversedCopy ? 2 : 1;
  for (int copy = 0; copy < copies; ++copy)
    for (Eigen::Index f = 0; f < s.F.cols(); ++f) {
      if (copy == 0) conn << s.F(0, f) << " " << s.F(1, f) << " " << s.F(2, f) << " ";
      else conn << s.F(0, f) << " " << s.F(2, f) << " " << s.F(1, f) << " ";
      offs << (offset += 3) << " ";
    }
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n"
    << "<Piece NumberOfPoints=\"" << s.V.cols() << "\" NumberOfPolys=\"" << copies * s.F.cols() << "\">\n"
    << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">" << pts.str()
    << "</DataArray></Points>\n<Polys><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">" << conn.str()
    << "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">" << offs.str()
    << "</DataArray></Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return x.str();
}

TriangleSurface evidence() { return readSurface(syntheticCase() / "exposed_cortex.vtp"); }

// A registration scene on the synthetic case; `model` keys are merged into it verbatim (text,
// so that JSON values cannot hold them: 1e400, repeated keys).
fs::path registrationScene(const fs::path& dir, const std::string& modelText) {
  const fs::path c = syntheticCase();
  const std::string text = "{\"preop\": {\"image\": \"" + (c / "preop_t1.nrrd").string() + "\", \"labels\": \"" +
                           (c / "preop_labels.nrrd").string() + "\"},\n \"intraop\": {\"surface\": \"" +
                           (c / "exposed_cortex.vtp").string() + "\"},\n \"model\": {" + modelText + "}}\n";
  spit(dir / "scene.json", text);
  return dir / "scene.json";
}

std::vector<Case> cases() {
  const std::string wrong = "wrong result with exit 0", crash = "crash", unbounded = "unbounded time or memory",
                    sets = "output set not one unit", codes = "wrong exit code or misleading message";
  std::vector<Case> v;
  // --- inputs once read as something else, exit 0
  v.push_back({wrong, "labelmap .nii cut mid-data", [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "cut.nii");
                 fs::resize_file(p, fs::file_size(p) * 2 / 3);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"cut.nii", "truncated"}});
  v.push_back({wrong, "labelmap .nii.gz cut short", [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "cut.nii.gz");
                 fs::resize_file(p, fs::file_size(p) / 2);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"cut.nii.gz"}});
  v.push_back({wrong, "labelmap .nii.gz with a bad CRC-32", [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "crc.nii.gz");
                 std::string b = fileBytes(p);
                 b[b.size() - 8] ^= 0x5a;
                 spit(p, b);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"crc.nii.gz", "corrupt gzip data"}});
  v.push_back({wrong, "gzip NRRD labelmap with flipped data bytes", [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "flipped.nrrd");
                 std::string b = fileBytes(p);
                 const std::size_t data = b.find("\n\n") + 2;
                 b[data + (b.size() - data) / 2] ^= 0xff;
                 spit(p, b);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"flipped.nrrd", "gzip"}});
  v.push_back({wrong, "binary STL surface cut in half", [](const fs::path& d, const fs::path& o) {
                 const std::string b = binaryStl(evidence());
                 spit(d / "half.stl", b.substr(0, 84 + 50 * ((b.size() - 84) / 100)));
                 return registerArgs(o, "", "", (d / "half.stl").string());
               }, 3, {"half.stl", "size mismatch"}});
  v.push_back({wrong, ".vtp triangle referencing point 100000", [](const fs::path& d, const fs::path& o) {
                 TriangleSurface s = evidence();
                 s.F(1, 0) = 100000;
                 spit(d / "index.vtp", vtp(s));
                 return registerArgs(o, "", "", (d / "index.vtp").string());
               }, 3, {"index.vtp", "references point 100000"}});
  v.push_back({wrong, "surface together with its reversed copy", [](const fs::path& d, const fs::path& o) {
                 spit(d / "both.vtp", vtp(evidence(), true));
                 return registerArgs(o, "", "", (d / "both.vtp").string());
               }, 3, {"both.vtp", "orientations cancel"}});
  v.push_back({wrong, "surface with a NaN point", [](const fs::path& d, const fs::path& o) {
                 TriangleSurface s = evidence();
                 s.V(2, s.F(0, 0)) = std::numeric_limits<double>::quiet_NaN();
                 spit(d / "nan.vtp", replaceAll(vtp(s), "nan", "NaN"));
                 return registerArgs(o, "", "", (d / "nan.vtp").string());
               }, 3, {"nan.vtp", "non-finite"}});
  v.push_back({wrong, "legacy .vtk surface with a non-number in POLYGONS (crashed VTK's reader)",
               [](const fs::path& d, const fs::path& o) {
                 spit(d / "token.vtk", "# vtk DataFile Version 4.2\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n"
                                       "0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n\xd5 0 1 2\n");
                 return registerArgs(o, "", "", (d / "token.vtk").string());
               }, 3, {"token.vtk", "POLYGONS"}});
  // --- inputs that once crashed the process
  v.push_back({crash, "labelmap with spacing (0, 0, 0)", [](const fs::path& d, const fs::path& o) {
                 return registerArgs(o, labelsWithDirections(d, "zero.nhdr", "(0,0,0) (0,0,0) (0,0,0)").string(), "", "");
               }, 3, {"zero.nhdr"}});
  v.push_back({crash, "solve scene with \"threads\": 100000", [](const fs::path& d, const fs::path& o) {
                 nlohmann::json j = cubeScene(d);
                 j["solver"]["threads"] = 100000;
                 return "solve --quiet --scene " + writeScene(j, d).string() + " --out " + o.string();
               }, 3, {"threads"}});
  // --- requests that once ran without bound
  v.push_back({unbounded, "--mesh-size-mm 0.1", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--mesh-size-mm 0.1");
               }, 3, {"--mesh-size-mm", "predicts"}});
  v.push_back({unbounded, "--label-size 3:0.001", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--label-size 3:0.001");
               }, 3, {"label", "predicts"}});
  v.push_back({unbounded, "--tolerance-mm 1e-300", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--tolerance-mm 1e-300");
               }, 3, {"--tolerance-mm"}});
  v.push_back({unbounded, "explicit solve with duration_s 1e308", [](const fs::path& d, const fs::path& o) {
                 nlohmann::json j = cubeScene(d);
                 j["solver"] = {{"type", "explicit"}, {"duration_s", 1e308}, {"threads", 1}};
                 return "solve --quiet --scene " + writeScene(j, d).string() + " --out " + o.string();
               }, 3, {"duration_s"}});
  // --- output sets
  v.push_back({sets, "solve outputs naming ../ (outside --out)", [](const fs::path& d, const fs::path& o) {
                 nlohmann::json j = cubeScene(d);
                 j["outputs"] = {{"result", "../escaped.vtu"}};
                 return "solve --quiet --scene " + writeScene(j, d).string() + " --out " + o.string();
               }, 3, {"outputs.result"}});
  v.push_back({sets, "solve outputs with result and report of one name", [](const fs::path& d, const fs::path& o) {
                 nlohmann::json j = cubeScene(d);
                 j["outputs"] = {{"result", "same.json"}, {"report", "same.json"}};
                 return "solve --quiet --scene " + writeScene(j, d).string() + " --out " + o.string();
               }, 3, {"same.json"}});
  // --- exit codes and messages
  v.push_back({codes, "image header claiming 100000^3 voxels", [](const fs::path& d, const fs::path& o) {
                 std::ofstream(d / "huge.nrrd") << "NRRD0004\ntype: short\ndimension: 3\nsizes: 100000 100000 100000\n"
                                                   "encoding: raw\nendian: little\nspace: left-posterior-superior\n"
                                                   "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (0,0,0)\n\n";
                 return registerArgs(o, (d / "huge.nrrd").string(), "", "");
               }, 3, {"huge.nrrd"}});
  v.push_back({codes, "scene number 1e400", [](const fs::path& d, const fs::path& o) {
                 return "register --quiet --scene " + registrationScene(d, "\"mesh_size_mm\": 1e400").string() +
                        " --out " + o.string();
               }, 3, {"scene.json"}});
  v.push_back({codes, "scene key given twice", [](const fs::path& d, const fs::path& o) {
                 return "register --quiet --scene " +
                        registrationScene(d, "\"mesh_size_mm\": 8, \"mesh_size_mm\": 6").string() + " --out " + o.string();
               }, 3, {"scene.json", "given twice"}});
  v.push_back({codes, "model.label_roles.brain 4294967297 (wraps to 1 in 32 bits)", [](const fs::path& d, const fs::path& o) {
                 return "register --quiet --scene " +
                        registrationScene(d, "\"label_roles\": {\"brain\": [4294967297]}").string() + " --out " + o.string();
               }, 3, {"model.label_roles.brain"}});
  v.push_back({codes, "model.label_roles.fixed [99] (absent from the labelmap)", [](const fs::path& d, const fs::path& o) {
                 return "register --quiet --scene " + registrationScene(d, "\"label_roles\": {\"fixed\": [99]}").string() +
                        " --out " + o.string();
               }, 3, {"label_roles.fixed", "label 99", "preop_labels.nrrd"}});
  v.push_back({codes, "--label-table naming neither a built-in table nor a file", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--label-table freesurfr");
               }, 3, {"--label-table", "freesurfr"}});
  v.push_back({codes, "labelmap with no brain label under its table", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--brain-labels none");
               }, 3, {"preop_labels.nrrd", "role brain", "--brain-labels"}});
  v.push_back({codes, "file name longer than the file system allows", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "/tmp/" + std::string(300, 'x') + ".nrrd", "", "");
               }, 2, {"--labels", "xxxxxxxx"}});
  v.push_back({codes, "--mesh-size-mm nan", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "", "", "", "--mesh-size-mm nan");
               }, 3, {"--mesh-size-mm"}});
  v.push_back({codes, "/dev/null as the labelmap", [](const fs::path&, const fs::path& o) {
                 return registerArgs(o, "/dev/null", "", "");
               }, 3, {"/dev/null", "not a regular file"}});
  v.push_back({codes, "header-only NIfTI labelmap", [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "header.nii");
                 fs::resize_file(p, 352);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"header.nii", "truncated"}});
  v.push_back({codes, "NIfTI with an unknown datatype (the NIfTI library printed its own lines)",
               [](const fs::path& d, const fs::path& o) {
                 const fs::path p = labelsAs(d, "datatype.nii");
                 std::string b = fileBytes(p);
                 b[70] = 0x7f;
                 b[71] = 0;
                 spit(p, b);
                 return registerArgs(o, p.string(), "", "");
               }, 3, {"datatype.nii", "bad datatype"}});
  v.push_back({codes, "T1 that does not overlap the labelmap", [](const fs::path& d, const fs::path& o) {
                 ScalarImage t1 = readScalarImage(syntheticCase() / "preop_t1.nrrd");
                 t1.geometry.origin += Eigen::Vector3d(500, 0, 0);
                 writeScalarImage(t1, d / "far.nrrd");
                 return registerArgs(o, "", (d / "far.nrrd").string(), "");
               }, 3, {"far.nrrd", "overlap"}});
  v.push_back({codes, "evidence surface of another frame (300 mm off), refused before meshing",
               [](const fs::path& d, const fs::path& o) {
                 TriangleSurface s = evidence();
                 s.V.row(0).array() += 300.0;
                 spit(d / "far.vtp", vtp(s));
                 return registerArgs(o, "", "", (d / "far.vtp").string());
               }, 3, {"far.vtp", "from the box of the brain"}});
  v.push_back({codes, "labelmap with a non-orthogonal direction", [](const fs::path& d, const fs::path& o) {
                 return registerArgs(o, labelsWithDirections(d, "skew.nhdr", "(2,0,0) (1,2,0) (0,0,2)").string(), "", "");
               }, 3, {"skew.nhdr", "orthonormal"}});
  v.push_back({codes, "--out under a regular file (unwritable), found before any work",
               [](const fs::path& d, const fs::path&) {
                 spit(d / "plain", "x");
                 return registerArgs(d / "plain" / "out", "", "", "");
               }, 5, {"plain"}});
  v.push_back({sets, "a second run into an --out that a running one holds", [](const fs::path& d, const fs::path& o) {
                 // The running one: this process holds the lock as a run does (flock on .NAME.lock).
                 const fs::path lock = o.parent_path() / ("." + o.filename().string() + ".lock");
                 static int fd = -1;
                 if (fd >= 0) ::close(fd);
                 fd = ::open(lock.c_str(), O_CREAT | O_RDWR, 0644);
                 EXPECT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
                 (void)d;
                 return registerArgs(o, "", "", "");
               }, 3, {"another brainshift run"}});
  return v;
}

}  // namespace

TEST(HostileInputs, EveryCaseGetsItsExitCodeAndOneMessageNamingTheInputAndLeavesOutAsItWas) {
  ScratchDir scratch("hostile");
  ASSERT_TRUE(fs::exists(syntheticCase() / "exposed_cortex.vtp"));
  std::vector<Row> rows;
  int n = 0;
  for (const Case& c : cases()) {
    SCOPED_TRACE(c.what);
    const fs::path dir = scratch.path / ("case" + std::to_string(++n));
    fs::create_directories(dir);
    const fs::path out = dir / "out";
    // An old output set in --out: a refused run must leave it exactly as it was.
    fs::create_directories(out);
    spit(out / "report.json", "{\"old\": true}\n");
    const auto before = filesIn(out);
    const std::string args = c.make(dir, out);
    const CliRun r = runCli(args);
    const std::vector<std::string> msg = lines(r.out);
    EXPECT_EQ(r.code, c.exit) << r.out;
    ASSERT_FALSE(msg.empty());
    // One message, nothing printed before it (a usage error adds CLI11's "Run with --help" line).
    EXPECT_EQ(msg.size(), r.code == 2 ? 2u : 1u) << r.out;
    for (const auto& name : c.names) EXPECT_NE(r.out.find(name), std::string::npos) << name << " not in: " << r.out;
    EXPECT_EQ(filesIn(out), before) << "--out changed";
    EXPECT_EQ(fileBytes(out / "report.json"), "{\"old\": true}\n");
    std::string left = filesIn(out) == before ? "the old set, unchanged" : "CHANGED";
    for (const auto& f : filesIn(dir))
      if (f.rfind(".out.staging", 0) == 0) left += "; a staging directory remains", ADD_FAILURE() << f;
    const std::string shortPath = (dir / "").string();
    rows.push_back({c.group, c.what, replaceAll(replaceAll(args, shortPath, ""), (syntheticCase() / "").string(), "case/"),
                    replaceAll(replaceAll(msg.front(), shortPath, ""), (syntheticCase() / "").string(), "case/"),
                    left, r.code});
  }
  const std::vector<std::string> order = {"wrong result with exit 0", "crash", "unbounded time or memory",
                                          "output set not one unit", "wrong exit code or misleading message"};
  std::stable_sort(rows.begin(), rows.end(), [&](const Row& a, const Row& b) {
    return std::find(order.begin(), order.end(), a.group) < std::find(order.begin(), order.end(), b.group);
  });
  if (const char* md = std::getenv("BRAINSHIFT_RELIABILITY_MD")) {
    std::ostringstream doc;
    doc << "# Reliability: what hostile inputs get\n\n"
           "Generated by `tools/reliability` from the test `HostileInputs` "
           "(tests/stability/test_hostile_inputs.cpp): each row is a bad input that test makes from a\n"
           "small synthetic case (`phantom --spacing 2 --intraop small`), the command it runs, and what the\n"
           "command did: its exit code, its one line of output, and what was left in `--out` (which held an\n"
           "old output set before the run). Paths are shortened: `case/` is the synthetic case, `out` the\n"
           "output directory. The test fails if any row differs from its expectation, so the table is\n"
           "what `tools/test` checks. Exit codes: 2 bad command line, 3 unusable input, 4 computation\n"
           "failed with a status, 5 output not written (README.md).\n\n"
           "| kind of failure it used to get | input | exit | message | --out afterwards |\n"
           "|---|---|---|---|---|\n";
    for (const Row& row : rows)
      doc << "| " << cell(row.group) << " | " << cell(row.what) << "<br>`" << cell(row.command) << "` | " << row.exit
          << " | " << cell(row.message) << " | " << cell(row.left) << " |\n";
    doc << "\nThe other defences, not rows of this table:\n\n"
           "- **Readers under fuzzing.** `tools/fuzz` feeds libFuzzer-mutated files to the image (NRRD,\n"
           "  NIfTI, MetaImage), surface (.vtp, .vtk, .stl), point-list (.mrk.json, .fcsv), node-table,\n"
           "  colour-table (.ctbl, FreeSurfer LUT) and scene readers, built with ASan and UBSan; a crash, leak, UB report, timeout or allocation above\n"
           "  2 GiB fails it; `tools/test` runs it: first the inputs that once broke a reader\n"
           "  (tests/fuzz/regressions/), then a fixed-seed run per reader. Leaks inside ITK and VTK, which the\n"
           "  project cannot free, are listed with their reason in tests/fuzz/lsan.supp.\n"
           "- **Killed runs.** `OutputStaging.KilledRunsLeaveOneCompleteSet` kills jobs with SIGKILL at\n"
           "  100 random moments, the commit included, and checks that --out holds the complete old set\n"
           "  or the complete new one, never a mix, and that the next run removes the killed runs'\n"
           "  staging directories.\n"
           "- **Disk full.** `DiskFull.ReplacingARunOnAFullDiskKeepsOneCompleteSet` (needs root: it mounts\n"
           "  a small tmpfs) replaces an earlier set with free space from 0.1 to 1.6 new sets: every run\n"
           "  exits 5 naming the output with the earlier set byte for byte, or 0 with the complete new\n"
           "  set; none ends by a signal (ITK's PNG writer freed twice and HDF5 crashed in H5Fclose on\n"
           "  a full disk: figures and .h5 files are now built in memory and written by plain writes).\n"
           "- **Memory errors and undefined behaviour in the whole suite.** `tools/test --sanitize`\n"
           "  builds every test with AddressSanitizer and UndefinedBehaviorSanitizer and runs them.\n"
           "- **Reader-level cases** (each with its own test in tests/image, tests/mesh, tests/report and\n"
           "  tests/pipeline): the same refusals through the library API, with the exact sizes, keys\n"
           "  and ranges each message gives.\n";
    const std::string text = doc.str();
    writeAtomically(md, [&](const fs::path& tmp) { spit(tmp, text); });
  }
}
