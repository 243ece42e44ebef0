#pragma once
// PNG figures of the registration: sections through a point (e.g. the tumour COG) of the
// preop T1 with label contours, and of the displacement magnitude with a colour bar.
// Sections are sampled in physical space on a square grid, so oblique images are shown
// in true anatomical orientation: radiological convention (patient left on the image
// right); axial seen from the feet with anterior up, coronal from the front with superior up.
#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift {

enum class SectionPlane {
  Axial,    ///< normal S; image columns +L, rows +P
  Coronal,  ///< normal P; image columns +L, rows −S (superior up)
};

using Rgb = std::array<unsigned char, 3>;

/// Contour of one label of one labelmap, drawn 1 pixel wide.
struct ContourLayer {
  const LabelImage* labels = nullptr;  ///< labelmap (sampled by nearest neighbour)
  Label label = 0;                     ///< label to outline
  Rgb colour{255, 0, 0};               ///< contour colour
};

/// One entry of a figure's legend: a colour swatch and its text.
struct LegendEntry {
  Rgb colour{255, 255, 255};  ///< swatch colour (a contour's)
  std::string text;           ///< e.g. "PREOP"
};

/// What a figure says about itself (nothing by default). Text is drawn with built-in glyphs:
/// upper-case letters, digits, space and . , : ; - + = ( ) / | and lower-case m.
struct FigureAnnotations {
  bool enabled = false;              ///< draw the annotations below and on the section
  std::string title;                 ///< first line below the section (e.g. the slice position)
  std::vector<LegendEntry> legend;   ///< second line below the section: swatch + text per entry
  bool orientation = true;           ///< the patient directions at the section's edges, as Slicer shows them (R/L, A/P, S/I)
  int scale = 2;                     ///< glyph pixel size (1: 3×5-pixel letters)
};

/// Section grid and rendering.
struct SectionOptions {
  double pixelMm = 1.0;     ///< in-plane sampling step, mm
  double widthMm = 160;     ///< field of view along the image columns, mm (centred on the point)
  double heightMm = 160;    ///< field of view along the image rows, mm
  double windowLow = std::numeric_limits<double>::quiet_NaN();   ///< grey (T1) or colour-map (|d|, mm) value shown black/darkest; NaN: 1st percentile (T1) or 0 (|d|)
  double windowHigh = std::numeric_limits<double>::quiet_NaN();  ///< value shown white/brightest; NaN: 99th percentile (T1) or the section's max (|d|)
  double scaleBarMm = 10;   ///< length of the white scale bar drawn bottom-left, mm (0: none)
  int contourPixels = 1;    ///< contour line width, pixels (the scale bar is twice as thick)
  std::optional<Eigen::Vector3d> viewCentre;  ///< LPS point the field of view is centred on (projected onto the section); default: the section point
  FigureAnnotations annotations;  ///< title, legend, orientation letters, scale-bar length (off by default)
};

/// What was drawn.
struct FigureInfo {
  int width = 0;          ///< PNG width, pixels
  int height = 0;         ///< PNG height, pixels
  int sectionWidth = 0;   ///< width of the section part (the colour bar, if any, is to its right)
  int sectionHeight = 0;  ///< height of the section part (the annotations, if any, are below it)
  double windowLow = 0;   ///< value mapped to the darkest colour
  double windowHigh = 0;  ///< value mapped to the brightest colour
};

/// Pixel (column, row) of the section grid that an LPS point projects to (nearest pixel).
/// The section passes through `centre`; the field of view is centred on options.viewCentre.
Eigen::Vector2i sectionPixel(const Eigen::Vector3d& centre, SectionPlane plane, const SectionOptions& options,
                             const Eigen::Vector3d& point);

/// Grey section of `t1` (trilinear) through `centre` with the contours overlaid in order.
/// Throws OutputError naming the file when it cannot be written.
FigureInfo writeSectionFigure(const ScalarImage& t1, const std::vector<ContourLayer>& contours,
                              const Eigen::Vector3d& centre, SectionPlane plane, const std::filesystem::path& png,
                              const SectionOptions& options = {});

/// Section of |d| (mm) through `centre` in a viridis-like colour map, contours overlaid,
/// with a vertical colour bar on the right labelled with its low and high values in mm
/// (built-in digit glyphs; no font library).
FigureInfo writeDisplacementFigure(const DisplacementImage& field, const std::vector<ContourLayer>& contours,
                                   const Eigen::Vector3d& centre, SectionPlane plane,
                                   const std::filesystem::path& png, const SectionOptions& options = {});

}  // namespace brainshift
