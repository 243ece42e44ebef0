#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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
