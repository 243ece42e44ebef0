// The report on the synthetic phantom: a tumour placed elsewhere plays the part of the
// warped and intraop labelmaps, so every shift is known in closed form.
#include <gtest/gtest.h>

#include "phantom.h"
#include "png_test_util.h"
#include "report/figures.h"
#include "report/label_statistics.h"
#include "report/report_tables.h"
#include "report/structure_report.h"
#include "report_test_util.h"

using brainshift::test::at;
using brainshift::test::colourNear;
using brainshift::test::readPng;

namespace brainshift {
namespace {

PhantomCase phantom(const Eigen::Vector3d& tumourCentre) {
  PhantomOptions o;
  o.spacing = 2.0;
  o.tiltDeg = 20;  // oblique grid: COGs and sections must still land on the anatomy
  o.tumourCentre = tumourCentre;
  return makePhantom(o);
}

TEST(PhantomReport, TumourShiftAndFiguresOnAnObliquePhantom) {
  const PhantomOptions defaults;
  const Eigen::Vector3d c0 = defaults.tumourCentre, predictedShift(3, 2, -4), observedShift(4, 2, -3);
  const auto preop = phantom(c0);
  const auto predicted = phantom(c0 + predictedShift);
  const auto intraop = phantom(c0 + observedShift);

  const auto rows = structureReports(preop.labels, predicted.labels, &intraop.labels,
                                     {{kTumour, "tumour"}, {kVentricles, "ventricles"}});
  const auto& tumour = rows[0];
  const double h = 2.0;
  EXPECT_LT((tumour.preopCog - c0).norm(), 0.1 * h);
  EXPECT_LT((tumour.predictedShift - predictedShift).norm(), 0.1 * h);
  EXPECT_LT((*tumour.shiftError - (predictedShift - observedShift)).norm(), 0.1 * h);
  // 30 mm balls √2 mm apart: Dice from the lens formula, HD ≈ √2 mm (± a voxel).
  const double R = defaults.tumourDiameter / 2, d = std::sqrt(2.0);
  EXPECT_NEAR(*tumour.dice, (4 * R + d) * (2 * R - d) * (2 * R - d) / (16 * R * R * R), 0.03);
  EXPECT_NEAR(*tumour.hausdorffMaxMm, d, h);
  EXPECT_NEAR(*tumour.hausdorff95Mm, d, h);
  // The ventricles did not move (the tumour sits apart from them).
  EXPECT_LT(rows[1].predictedShift.norm(), 0.1 * h);
  EXPECT_GT(*rows[1].dice, 0.99);

  const auto dir = test::scratchDir("phantom_report");
  RegistrationReport report;
  report.caseName = "phantom";
  report.structures = rows;
  report.timings = {{"phantom", 0.0}};
  const Rgb preopColour{255, 255, 0}, predictedColour{255, 0, 0}, intraopColour{0, 255, 255};
  const std::vector<ContourLayer> layers = {{&preop.labels, kTumour, preopColour},
                                            {&predicted.labels, kTumour, predictedColour},
                                            {&intraop.labels, kTumour, intraopColour},
                                            {&preop.labels, kVentricles, {0, 255, 0}},
                                            {&predicted.labels, kVentricles, {255, 0, 255}},
                                            {&intraop.labels, kVentricles, {0, 128, 255}}};
  SectionOptions o;
  o.widthMm = o.heightMm = 200;
  o.viewCentre = kPhantomBrainCentre;  // the whole head in view, the plane through the tumour
  for (auto plane : {SectionPlane::Axial, SectionPlane::Coronal}) {
    const std::string name = plane == SectionPlane::Axial ? "axial.png" : "coronal.png";
    const auto info = writeSectionFigure(preop.t1, layers, tumour.preopCog, plane, dir / name, o);
    EXPECT_EQ(info.width, 201);
    EXPECT_GT(info.windowHigh, info.windowLow);
    report.figures.push_back(name);
  }
  // The preop tumour contour crosses the line through the COG along L at ±R.
  {
    const auto png = readPng(dir / "axial.png");
    for (double side : {-1.0, 1.0}) {
      const Eigen::Vector3d edge = tumour.preopCog + side * R * Eigen::Vector3d::UnitX();
      EXPECT_TRUE(colourNear(png, sectionPixel(tumour.preopCog, SectionPlane::Axial, o, edge), preopColour, 2));
    }
  }
  // |d|: a smooth bump of 6 mm at the tumour, decaying with distance (σ = 25 mm).
  DisplacementImage field;
  field.geometry = preop.labels.geometry;
  field.data.resize(field.geometry.voxelCount());
  const auto& g = field.geometry;
  for (int k = 0; k < g.size[2]; ++k)
    for (int j = 0; j < g.size[1]; ++j)
      for (int i = 0; i < g.size[0]; ++i) {
        const Eigen::Vector3d x = g.indexToPhysical(Eigen::Vector3d(i, j, k));
        const double a = 6 * std::exp(-(x - c0).squaredNorm() / (2 * 25.0 * 25.0));
        field.data[g.linear(i, j, k)] = Eigen::Vector3f(0, 0, static_cast<float>(-a));
      }
  const auto info = writeDisplacementFigure(field, {layers[0], layers[3]}, tumour.preopCog, SectionPlane::Axial,
                                            dir / "displacement.png", o);
  EXPECT_NEAR(info.windowHigh, 6.0, 0.1);  // the section passes through the bump's peak
  report.figures.push_back("displacement.png");
  const auto files = writeReport(report, dir);
  EXPECT_GE(files.files.size(), 8u);
}

}  // namespace
}  // namespace brainshift
