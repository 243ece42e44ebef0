#include "report/figures.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "png_test_util.h"
#include "report_test_util.h"

using brainshift::test::at;
using brainshift::test::colourNear;
using brainshift::test::readPng;

namespace brainshift {
namespace {

bool similar(const Rgb& a, const Rgb& b, int tolerance) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(int(a[c]) - int(b[c])) > tolerance) return false;
  return true;
}

const Eigen::Vector3d kCog(22.4, -31.6, 18.2);
const Rgb kPreop{255, 255, 0}, kPredicted{255, 0, 0}, kIntraop{0, 255, 255};

struct Scene {
  ImageGeometry grid = test::obliqueGrid(kCog, 72, 30, {1.2, 1.0, 0.9});
  ScalarImage t1;
  LabelImage preop, predicted, intraop;
  Scene() {
    t1.geometry = grid;
    t1.data.assign(grid.voxelCount(), 0.0f);
    for (int k = 0; k < grid.size[2]; ++k)
      for (int j = 0; j < grid.size[1]; ++j)
        for (int i = 0; i < grid.size[0]; ++i) {
          const double r = (grid.indexToPhysical(Eigen::Vector3d(i, j, k)) - kCog).norm();
          t1.data[grid.linear(i, j, k)] = r < 30 ? static_cast<float>(100 + r) : 0.0f;  // grey head, dark air
        }
    preop = test::ball(grid, kCog, 10, 3);
    predicted = test::ball(grid, kCog + Eigen::Vector3d(4, 0, 0), 10, 3);    // moved 4 mm to the patient's left
    intraop = test::ball(grid, kCog + Eigen::Vector3d(0, 0, 5), 10, 3);      // moved 5 mm superior
  }
  std::vector<ContourLayer> layers() const {
    return {{&preop, 3, kPreop}, {&predicted, 3, kPredicted}, {&intraop, 3, kIntraop}};
  }
};

TEST(Figures, AxialSectionHasContoursWhereTheLabelsAre) {
  const Scene s;
  const auto dir = test::scratchDir("figures_axial");
  SectionOptions o;
  o.widthMm = 80;
  o.heightMm = 60;
  const auto info = writeSectionFigure(s.t1, s.layers(), kCog, SectionPlane::Axial, dir / "axial.png", o);
  const auto png = readPng(dir / "axial.png");
  const auto size = png->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(size[0], 81u);
  EXPECT_EQ(size[1], 61u);
  EXPECT_EQ(info.width, 81);
  // Centre: grey (inside the head, no contour).
  const auto centre = sectionPixel(kCog, SectionPlane::Axial, o, kCog);
  EXPECT_EQ(centre, Eigen::Vector2i(40, 30));
  const Rgb c = at(png, 40, 30);
  EXPECT_TRUE(c[0] == c[1] && c[1] == c[2] && c[0] > 0);
  // Preop contour 10 mm from the COG towards posterior (image down) and towards the
  // patient's right (image left); the predicted one 14 mm to the patient's left.
  EXPECT_TRUE(colourNear(png, sectionPixel(kCog, SectionPlane::Axial, o, kCog + Eigen::Vector3d(0, 10, 0)), kPreop));
  EXPECT_TRUE(colourNear(png, sectionPixel(kCog, SectionPlane::Axial, o, kCog + Eigen::Vector3d(-10, 0, 0)), kPreop));
  EXPECT_TRUE(colourNear(png, {40 + 14, 30}, kPredicted));
  EXPECT_FALSE(colourNear(png, {40 - 14, 30}, kPredicted, 2));  // not mirrored
  // Air outside the head is black; the scale bar (10 px) is white.
  EXPECT_EQ(at(png, 2, 2), (Rgb{0, 0, 0}));
  EXPECT_EQ(at(png, 10, 60 - 6), (Rgb{255, 255, 255}));
}

TEST(Figures, CoronalSectionShowsSuperiorUp) {
  const Scene s;
  const auto dir = test::scratchDir("figures_coronal");
  SectionOptions o;
  o.widthMm = o.heightMm = 70;
  writeSectionFigure(s.t1, s.layers(), kCog, SectionPlane::Coronal, dir / "coronal.png", o);
  const auto png = readPng(dir / "coronal.png");
  // Intraop ball moved 5 mm superior: its top at 15 mm above the COG = 15 rows up.
  EXPECT_TRUE(colourNear(png, {35, 35 - 15}, kIntraop));
  EXPECT_FALSE(colourNear(png, {35, 35 + 15}, kIntraop, 2));
  EXPECT_TRUE(colourNear(png, {35, 35 + 5}, kIntraop));
}

TEST(Figures, DisplacementMagnitudeWithColourBar) {
  const Scene s;
  DisplacementImage field;
  field.geometry = s.grid;
  field.data.resize(s.grid.voxelCount());
  for (int k = 0; k < s.grid.size[2]; ++k)
    for (int j = 0; j < s.grid.size[1]; ++j)
      for (int i = 0; i < s.grid.size[0]; ++i) {
        const Eigen::Vector3d x = s.grid.indexToPhysical(Eigen::Vector3d(i, j, k));
        // |d| grows linearly towards the patient's left: 0 at the COG's left-right position − 20 mm.
        field.data[s.grid.linear(i, j, k)] = Eigen::Vector3f(0, 0, static_cast<float>(std::max(0.0, 0.1 * (x.x() - kCog.x() + 20))));
      }
  const auto dir = test::scratchDir("figures_disp");
  SectionOptions o;
  o.widthMm = o.heightMm = 40;
  const auto info = writeDisplacementFigure(field, {{&s.preop, 3, {255, 255, 255}}}, kCog, SectionPlane::Axial,
                                            dir / "disp.png", o);
  const auto png = readPng(dir / "disp.png");
  const auto size = png->GetLargestPossibleRegion().GetSize();
  EXPECT_EQ(static_cast<int>(size[0]), info.width);
  EXPECT_GT(info.width, info.sectionWidth + 30);  // room for the colour bar and its labels
  EXPECT_NEAR(info.windowHigh, 4.0, 0.05);         // |d| at the section's left edge (+20 mm L)
  // Colour bar: brightest (yellow end) at the top, darkest at the bottom.
  const int barX = info.sectionWidth + 8 + 8;
  EXPECT_EQ(at(png, barX, 10), (Rgb{253, 231, 37}));
  EXPECT_EQ(at(png, barX, info.height - 11), (Rgb{68, 1, 84}));
  // The section: darkest at the patient's right edge, brightest at the left edge.
  // (Trilinear |d| across the kink of max(0, ·) at the right edge is ~0.05 mm, not 0.)
  EXPECT_TRUE(similar(at(png, 0, 20), {68, 1, 84}, 6));
  EXPECT_TRUE(similar(at(png, info.sectionWidth - 1, 5), {253, 231, 37}, 6));
  EXPECT_FALSE(similar(at(png, 20, 5), {253, 231, 37}, 30));  // mid-section: mid-range colour
  EXPECT_TRUE(colourNear(png, {20 + 10, 20}, {255, 255, 255}));  // tumour contour
}

// Annotations: a strip below the section with the title and a legend of the contour colours,
// the patient directions at the edges as Slicer shows them (axial: R left, L right, A up,
// P down), the scale bar's length. Told apart by glyph shape: R's top row is "110", L's "100".
TEST(Figures, AnnotatedSectionHasLegendAndOrientationLetters) {
  const Scene s;
  const auto dir = test::scratchDir("figures_annotated");
  SectionOptions o;
  o.widthMm = o.heightMm = 70;
  o.scaleBarMm = 0;  // its length label would reach the P at this small size
  o.annotations.enabled = true;
  o.annotations.scale = 2;
  o.annotations.title = "AXIAL, S 18.2 mm";
  o.annotations.legend = {{kPreop, "PREOP"}, {kPredicted, "PREDICTED"}};
  const auto info = writeSectionFigure(s.t1, s.layers(), kCog, SectionPlane::Axial, dir / "annotated.png", o);
  const auto png = readPng(dir / "annotated.png");
  EXPECT_EQ(info.sectionHeight, 71);
  EXPECT_EQ(info.height, 71 + 4 + 2 * 8 * 2);  // two lines of 5-row glyphs, scale 2
  EXPECT_EQ(static_cast<int>(png->GetLargestPossibleRegion().GetSize()[1]), info.height);
  // The section's pixels are where they were without annotations: the preop contour 10 mm
  // posterior of the COG is in the PNG where sectionPixel puts it.
  EXPECT_EQ(sectionPixel(kCog, SectionPlane::Axial, o, kCog), Eigen::Vector2i(35, 35));
  EXPECT_TRUE(colourNear(png, sectionPixel(kCog, SectionPlane::Axial, o, kCog + Eigen::Vector3d(0, 10, 0)), kPreop));
  // Legend: the first swatch (preop colour) at the start of the second line.
  const int legendY = 71 + 4 + 8 * 2;
  EXPECT_EQ(at(png, 4 + 3, legendY + 3), kPreop);
  // R at the left edge, L at the right, A at the top, P at the bottom (scale k = 2).
  const int k = 2, midY = 71 / 2 - 5 * k / 2;
  const Rgb white{255, 255, 255};
  EXPECT_EQ(at(png, 2 * k, midY), white);                      // R: top row, column 0
  EXPECT_EQ(at(png, 2 * k + k, midY), white);                  // R: top row, column 1
  const int lx = 71 - (3 + 1) * k - k;                         // L's left column
  EXPECT_EQ(at(png, lx, midY), white);                         // L: top row, column 0
  EXPECT_NE(at(png, lx + k, midY), white);                     // L: top row, column 1 is blank
  const int midX = 71 / 2 - (3 + 1) * k / 2;
  EXPECT_EQ(at(png, midX + k, 2 * k), white);                  // A: top row "010"
  EXPECT_EQ(at(png, midX, 71 - 5 * k - 2 * k), white);         // P: top row "110"
  // Without annotations nothing is added.
  o.annotations.enabled = false;
  EXPECT_EQ(writeSectionFigure(s.t1, s.layers(), kCog, SectionPlane::Axial, dir / "plain.png", o).height, 71);
}

TEST(Figures, UnwritableOutputIsAnOutputError) {
  const Scene s;
  EXPECT_THROW(writeSectionFigure(s.t1, {}, kCog, SectionPlane::Axial, "/nonexistent-dir/x.png"), OutputError);
}

}  // namespace
}  // namespace brainshift
