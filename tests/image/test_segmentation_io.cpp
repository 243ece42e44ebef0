#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "image/image_io.h"
#include "image/segmentation_io.h"

using namespace brainshift;
namespace fs = std::filesystem;

TEST(Segmentation, SlicerKeysPresentAndLabelsReadBack) {
  LabelImage lab;
  lab.geometry.size = {6, 5, 4};
  lab.geometry.origin = {10, -20, 30};
  lab.data.assign(lab.geometry.voxelCount(), 0);
  lab.data[lab.geometry.linear(1, 1, 1)] = 3;
  lab.data[lab.geometry.linear(4, 3, 2)] = 3;
  lab.data[lab.geometry.linear(2, 2, 2)] = 7;
  const fs::path p = fs::temp_directory_path() / "brainshift_test_seg.seg.nrrd";
  writeSegmentation(lab, {{3, "tumour", {200, 50, 50}}, {7, "ventricles", {0, 0, 255}}, {9, "absent", {1, 2, 3}}}, p);

  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const std::string header = text.substr(0, text.find("\n\n"));
  for (const char* key : {"Segment0_ID:=", "Segment0_Name:=tumour", "Segment0_Color:=",
                          "Segment0_LabelValue:=3", "Segment0_Layer:=0", "Segment0_Extent:=1 4 1 3 1 2",
                          "Segment1_LabelValue:=7", "Segment1_Layer:=0", "space: left-posterior-superior"})
    EXPECT_NE(header.find(key), std::string::npos) << "missing " << key << " in\n" << header;
  EXPECT_EQ(header.find("Segmentation_Extent"), std::string::npos);
  EXPECT_EQ(header.find("Segment2_"), std::string::npos) << "absent label must not become a segment";

  const LabelImage back = readLabelImage(p);
  EXPECT_EQ(back.data, lab.data);
  EXPECT_TRUE(back.geometry.origin.isApprox(lab.geometry.origin));
}

namespace {
// The NRRD header's key:=value pairs.
std::map<std::string, std::string> headerKeys(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::map<std::string, std::string> keys;
  std::string line;
  while (std::getline(in, line) && !line.empty()) {
    const auto at = line.find(":=");
    if (at != std::string::npos) keys[line.substr(0, at)] = line.substr(at + 2);
  }
  return keys;
}
}  // namespace

// Slicer's reader crops every segment of a shared layer to the first segment's Extent. Read
// back by that rule, every voxel of every label must survive, labels nobody named included.
TEST(Segmentation, SlicerCroppingRuleKeepsEveryVoxelOfEveryLabel) {
  LabelImage lab;
  lab.geometry.size = {8, 7, 6};
  lab.data.assign(lab.geometry.voxelCount(), 0);
  lab.data[lab.geometry.linear(1, 1, 1)] = 3;
  lab.data[lab.geometry.linear(2, 1, 1)] = 3;
  lab.data[lab.geometry.linear(6, 5, 4)] = 7;  // far from the first segment's own box
  lab.data[lab.geometry.linear(0, 6, 0)] = 5;  // not among the segments given
  const fs::path p = fs::temp_directory_path() / "brainshift_test_seg_extent.seg.nrrd";
  writeSegmentation(lab, {{3, "tumour", {200, 50, 50}}, {7, "ventricles", {0, 0, 255}}}, p);
  const auto keys = headerKeys(p);
  ASSERT_TRUE(keys.count("Segment0_Extent"));
  std::istringstream first(keys.at("Segment0_Extent"));
  int e[6];
  for (int& v : e) first >> v;
  int segments = 0;
  for (; keys.count("Segment" + std::to_string(segments) + "_LabelValue"); ++segments) {
    const std::string s = "Segment" + std::to_string(segments) + "_";
    EXPECT_EQ(keys.at(s + "Layer"), "0");
    const Label value = static_cast<Label>(std::stoi(keys.at(s + "LabelValue")));
    long inside = 0, total = 0;
    for (int k = 0; k < lab.geometry.size[2]; ++k)
      for (int j = 0; j < lab.geometry.size[1]; ++j)
        for (int i = 0; i < lab.geometry.size[0]; ++i) {
          if (lab.data[lab.geometry.linear(i, j, k)] != value) continue;
          ++total;
          inside += i >= e[0] && i <= e[1] && j >= e[2] && j <= e[3] && k >= e[4] && k <= e[5];
        }
    EXPECT_GT(total, 0);
    EXPECT_EQ(inside, total) << "label " << value << " loses voxels to Slicer's crop";
    if (value == 5) {
      EXPECT_EQ(keys.at(s + "Name"), "label5");
    }
  }
  EXPECT_EQ(segments, 3) << "every label value present gets a segment";
}
