#pragma once
// Synthetic brain phantom: a labelmap and a T1-like image of a brain-shaped head with a
// tumour, sampled from implicit shapes defined in LPS millimetres (so any grid, tilted or
// not, sees the same anatomy). Eigen + OpenMP only; deterministic for a seed.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "core/image_grid.h"

namespace brainshift {

/// Labels of the phantom's labelmap.
enum PhantomLabel : Label {
  kBackground = 0,
  kParenchyma = 1,
  kVentricles = 2,
  kTumour = 3,
  kBrainstem = 4,
  kCsf = 5,
  kSkull = 6,
};

/// LPS centre of the cerebrum, mm. Deliberately off (0,0,0) so origin bugs show; the
/// interhemispheric midline is the plane x = kPhantomBrainCentre.x().
inline const Eigen::Vector3d kPhantomBrainCentre{3.0, -17.0, 25.0};

/// Options of makePhantom. Lengths in mm, positions LPS (x<0 is patient right).
struct PhantomOptions {
  std::uint64_t seed = 1;                    ///< noise, bias-field and gyri-pattern phases
  double spacing = 1.0;                      ///< isotropic voxel size, mm
  Eigen::Vector3d tumourCentre{-32.0, -50.0, 41.0};  ///< LPS, mm; default right frontal, superficial
  double tumourDiameter = 30.0;              ///< mm; the sphere must lie inside the parenchyma
  double enhancingRim = 2.0;                 ///< bright tumour rim thickness (contrast T1), mm; 0 = none
  double tiltDeg = 0.0;                      ///< grid (direction matrix) rotation about the LPS axis (1,2,3)/√14, degrees; anatomy stays put
  double gyriDepth = 3.0;                    ///< depth of the cortical undulation (sulci), mm; 0 = smooth cortex
  double margin = 5.0;                       ///< minimum field of view beyond the skull on every side, mm (actual: up to +2)
  double noiseSigma = 20.0;                  ///< std dev of additive Gaussian T1 noise (white matter ~1000)
  double biasAmplitude = 0.1;                ///< smooth multiplicative bias field: gain in [1-a, 1+a], 0 <= a < 1
};

/// A generated case: labelmap and T1 image on the same grid.
struct PhantomCase {
  LabelImage labels;
  ScalarImage t1;
};

/// Builds the phantom. Throws InputError naming the option on bad options (non-positive
/// spacing or diameter, tumour not fully inside the parenchyma, ...).
PhantomCase makePhantom(const PhantomOptions& options);

/// Lower-case name of a phantom label ("parenchyma", "ventricles", ...), "label<N>" if unknown.
std::string labelName(Label label);

/// Slicer GenericAnatomyColors-like RGB colour of a phantom label (for .seg.nrrd).
std::array<unsigned char, 3> labelColor(Label label);

}  // namespace brainshift
