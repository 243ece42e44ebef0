// Label roles: names → roles (FreeSurfer, Slicer and plain names), the built-in tables, colour
// tables and .seg.nrrd segment names, and the resolution against a labelmap's labels.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <iterator>

#include "core/error.h"
#include "image/label_table.h"
#include "image/segmentation_io.h"
#include "pipeline/label_roles.h"

using namespace brainshift;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("brainshift_label_roles_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

std::map<Label, std::size_t> present(std::initializer_list<Label> labels) {
  std::map<Label, std::size_t> c{{0, 1000}};
  for (Label l : labels) c[l] = 10;
  return c;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(LabelRoles, NamesGiveRoles) {
  for (const char* n : {"parenchyma", "Brain", "Left-Cerebral-White-Matter", "Right-Cerebral-Cortex", "ctx-lh-1024",
                        "Left-Cerebellum-Cortex", "Left-Thalamus", "CC_Anterior", "WM-hypointensities", "Left-VentralDC",
                        "grey matter", "white_matter", "peritumoral edema", "Oedema"})
    EXPECT_EQ(roleOfName(n), LabelRole::Brain) << n;
  for (const char* n : {"tumour", "Tumor", "enhancing tumor", "Glioblastoma", "lesion 1", "Meningioma"})
    EXPECT_EQ(roleOfName(n), LabelRole::Tumour) << n;
  for (const char* n : {"ventricles", "Left-Lateral-Ventricle", "Right-Inf-Lat-Vent", "3rd-Ventricle",
                        "4th-Ventricle", "Left-choroid-plexus", "lateral ventricle"})
    EXPECT_EQ(roleOfName(n), LabelRole::Ventricles) << n;
  for (const char* n : {"brainstem", "Brain-Stem", "brain stem", "BRAIN_STEM", "pons", "spinal cord"})
    EXPECT_EQ(roleOfName(n), LabelRole::Fixed) << n;
  for (const char* n : {"csf", "CSF", "cerebrospinal fluid", "skull", "Unknown", "scalp", "background", "air",
                        "something else", "Globe_R", "Temporalis"})
    EXPECT_EQ(roleOfName(n), LabelRole::Outside) << n;
}

TEST(LabelRoles, DefaultTableWithoutABrainstemReportsItAndFixesTheMeshEnd) {
  // The first user: parenchyma 1, ventricles 2, tumour 3, no label 4.
  const LabelPlan p = resolveLabelRoles({}, present({1, 2, 3}), {}, "labels.nrrd");
  EXPECT_EQ(p.brain, std::vector<Label>{1});
  EXPECT_EQ(p.ventricles, std::vector<Label>{2});
  EXPECT_EQ(p.tumour, std::vector<Label>{3});
  EXPECT_TRUE(p.fixed.empty());
  EXPECT_EQ(p.meshed(), (std::vector<Label>{1, 2, 3}));
  bool noted = false;
  for (const auto& n : p.notes) noted |= n.find("no fixed-end (brainstem) label in labels.nrrd") != std::string::npos;
  EXPECT_TRUE(noted);
  EXPECT_EQ(p.names.at(3), "tumour");
}

TEST(LabelRoles, FreeSurferAsegWithOneFlag) {
  LabelRoleOptions o;
  o.table = "freesurfer";
  const LabelPlan p = resolveLabelRoles(o, present({2, 3, 4, 5, 7, 8, 10, 14, 15, 16, 24, 41, 42, 43, 44, 46, 47, 49,
                                                     251, 1024, 2024}),
                                        {}, "aseg.nii.gz");
  EXPECT_EQ(p.ventricles, (std::vector<Label>{4, 5, 14, 15, 43, 44}));
  EXPECT_EQ(p.fixed, std::vector<Label>{16});
  EXPECT_EQ(p.brain, (std::vector<Label>{2, 3, 7, 8, 10, 41, 42, 46, 47, 49, 251, 1024, 2024}));
  EXPECT_EQ(p.outside, std::vector<Label>{24});  // CSF
  EXPECT_TRUE(p.tumour.empty());
  EXPECT_EQ(p.names.at(16), "Brain-Stem");
}

TEST(LabelRoles, ExplicitListsOverrideTheNames) {
  LabelRoleOptions o;
  o.table = "freesurfer";
  o.tumour = std::vector<Label>{99};
  o.fixed = std::vector<Label>{};  // none
  const LabelPlan p = resolveLabelRoles(o, present({2, 4, 16, 99}), {}, "aseg.nrrd");
  EXPECT_EQ(p.tumour, std::vector<Label>{99});
  EXPECT_TRUE(p.fixed.empty());
  EXPECT_EQ(p.brain, (std::vector<Label>{2, 16}));  // the brainstem, not fixed, stays brain tissue
  EXPECT_TRUE(p.outside.empty());
  // With the brain listed too, what no list names is outside.
  o.brain = std::vector<Label>{2};
  EXPECT_EQ(resolveLabelRoles(o, present({2, 4, 16, 99}), {}, "aseg.nrrd").outside, std::vector<Label>{16});
  EXPECT_EQ(p.roleOf(99), LabelRole::Tumour);
  for (const auto& n : p.notes) EXPECT_EQ(n.find("label 99"), std::string::npos) << "a listed label noted as not meshed: " << n;
  EXPECT_EQ(p.names.at(99), "label99");
}

TEST(LabelRoles, ErrorsNameTheRoleTheOptionAndTheFile) {
  EXPECT_NE(errorOf([] { resolveLabelRoles({}, present({5, 6}), {}, "seg.nrrd"); }).find("seg.nrrd: no label has the role brain"),
            std::string::npos);
  LabelRoleOptions absent;
  absent.tumour = std::vector<Label>{7};
  EXPECT_NE(errorOf([&] { resolveLabelRoles(absent, present({1, 2}), {}, "l.nrrd"); })
                .find("--tumour-labels: label 7 is absent from l.nrrd"),
            std::string::npos);
  LabelRoleOptions twice;
  twice.tumour = std::vector<Label>{2};
  twice.ventricles = std::vector<Label>{2};
  EXPECT_NE(errorOf([&] { resolveLabelRoles(twice, present({1, 2}), {}, "l.nrrd"); }).find("label 2 is also listed by --tumour-labels"),
            std::string::npos);
  LabelRoleOptions table;
  table.table = "no-such-table";
  EXPECT_NE(errorOf([&] { resolveLabelRoles(table, present({1}), {}, "l.nrrd"); }).find("--label-table no-such-table"),
            std::string::npos);
}

TEST(LabelRoles, ColourTableFileGivesTheNames) {
  TempDir dir;
  const fs::path ctbl = dir.path / "case.ctbl";
  std::ofstream(ctbl) << "# Color table\n0 Background 0 0 0 0\n10 Brain 200 180 160 255\n"
                         "20 Lateral-Ventricles 0 0 255 255\n\n30 Tumor 255 0 0 255\n40 Brainstem 1 2 3 255\n";
  LabelRoleOptions o;
  o.table = ctbl.string();
  const LabelPlan p = resolveLabelRoles(o, present({10, 20, 30, 40}), {}, "l.nrrd");
  EXPECT_EQ(p.brain, std::vector<Label>{10});
  EXPECT_EQ(p.ventricles, std::vector<Label>{20});
  EXPECT_EQ(p.tumour, std::vector<Label>{30});
  EXPECT_EQ(p.fixed, std::vector<Label>{40});
  EXPECT_NE(p.source.find("case.ctbl"), std::string::npos);

  const fs::path bad = dir.path / "bad.ctbl";
  std::ofstream(bad) << "1 Brain 1 2 3 255\nseventy Tumor\n";
  EXPECT_NE(errorOf([&] { readColourTable(bad); }).find("bad.ctbl line 2"), std::string::npos);
  std::ofstream(bad, std::ios::trunc) << "1 Brain 1 2 3 255\n1 Tumor 1 1 1 255\n";
  EXPECT_NE(errorOf([&] { readColourTable(bad); }).find("listed twice"), std::string::npos);
}

TEST(LabelRoles, SegmentationNamesRoundTrip) {
  TempDir dir;
  LabelImage labels;
  labels.geometry.size = {4, 4, 4};
  labels.data.assign(64, 0);
  labels.data[1] = 7;
  labels.data[2] = 3;
  labels.data[5] = 12;
  const fs::path seg = dir.path / "case.seg.nrrd";
  writeSegmentation(labels, {{7, "Brain parenchyma", {1, 2, 3}}, {3, "Lateral ventricles", {1, 2, 3}}, {12, "Tumor", {1, 2, 3}}}, seg);
  const Segmentation read = readSegmentation(seg, rolePriority);
  EXPECT_EQ(read.layers, 1);
  EXPECT_EQ(read.labels.data, labels.data);  // one layer: the values as written
  EXPECT_EQ(read.names, (std::map<Label, std::string>{{3, "Lateral ventricles"}, {7, "Brain parenchyma"}, {12, "Tumor"}}));
  const LabelPlan p = resolveLabelRoles({}, present({3, 7, 12}), read.names, seg);
  EXPECT_EQ(p.brain, std::vector<Label>{7});
  EXPECT_EQ(p.ventricles, std::vector<Label>{3});
  EXPECT_EQ(p.tumour, std::vector<Label>{12});
  // A plain labelmap has no segment names.
  EXPECT_TRUE(readSegmentation(fs::path(BRAINSHIFT_SOURCE_DIR) / "tests/fuzz/corpus/image/labels_raw.nrrd", rolePriority)
                  .names.empty());
}

// Slicer stores overlapping segments as layers (a 4-D NRRD, one component per layer): here
// the tumour in layer 1 (listed first) inside the brain painted over the whole 4³ block in
// layer 0, both with value 1. Flattened, the tumour's voxels are the tumour's although the
// brain comes later (the tumour's priority is higher), the rest the brain's, each segment
// numbered by its order in the file.
TEST(LabelRoles, OverlappingSegmentsAreFlattenedByRole) {
  TempDir dir;
  const fs::path seg = dir.path / "layers.seg.nrrd";
  std::string header =
      "NRRD0004\ntype: unsigned char\ndimension: 4\nspace: left-posterior-superior\nsizes: 2 4 4 4\n"
      "space directions: none (1,0,0) (0,1,0) (0,0,1)\nkinds: list domain domain domain\nendian: little\n"
      "encoding: raw\nspace origin: (0,0,0)\n"
      "Segment0_Name:=Tumor\nSegment0_LabelValue:=1\nSegment0_Layer:=1\n"
      "Segment1_Name:=Brain\nSegment1_LabelValue:=1\nSegment1_Layer:=0\n\n";
  std::string voxels;
  std::size_t tumour = 0;
  for (int v = 0; v < 64; ++v) {
    const bool inTumour = v % 4 >= 2 && (v / 4) % 4 >= 2;  // i, j in 2..3
    tumour += inTumour;
    voxels += '\1';
    voxels += inTumour ? '\1' : '\0';
  }
  std::ofstream(seg, std::ios::binary) << header << voxels;
  const Segmentation read = readSegmentation(seg, rolePriority);
  EXPECT_EQ(read.layers, 2);
  EXPECT_EQ(read.names, (std::map<Label, std::string>{{1, "Tumor"}, {2, "Brain"}}));
  ASSERT_EQ(read.labels.data.size(), 64u);
  std::size_t tumourVoxels = 0;
  for (int v = 0; v < 64; ++v) {
    const bool inTumour = v % 4 >= 2 && (v / 4) % 4 >= 2;
    EXPECT_EQ(read.labels.data[v], inTumour ? 1 : 2) << v;
    tumourVoxels += read.labels.data[v] == 1;
  }
  EXPECT_EQ(tumourVoxels, tumour);
  // A segment in a layer the file does not have is refused, naming the file and the segment.
  header.replace(header.find("Segment0_Layer:=1"), 17, "Segment0_Layer:=5");
  std::ofstream(seg, std::ios::binary | std::ios::trunc) << header << voxels;
  EXPECT_NE(errorOf([&] { readSegmentation(seg, rolePriority); }).find("'Tumor' is in layer 5"), std::string::npos);
}
