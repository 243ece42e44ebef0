#pragma once
// Options of the intraoperative half of a synthetic case (intraop_case.h): where the skull
// is opened, how far the cortex sinks, the richer "truth" model that produces the shift,
// and how the intraop scan is degraded. Lengths mm, stresses Pa, positions LPS.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace brainshift {

/// The opening in the skull and the load it causes.
/// The craniotomy axis a is `direction` (normalised); its centre c is the truth-mesh cortex
/// node nearest the line kPhantomBrainCentre + t a among the outermost ones, and the opening
/// is the cylinder of axis a through c. Cortex nodes under
/// the opening — nodes of exterior parenchyma facets with radial distance ρ = |(X−c) −
/// ((X−c)·a) a| < radiusMm and axial position (X−c)·a > −radiusMm — sink along −a:
///   u(X) = −depthMm · cos²(π ρ / (2 radiusMm)) · a     (max at the centre, 0 at the rim).
/// −a stands for gravity with the patient positioned craniotomy-up (the usual set-up), so
/// "inward normal" and "gravity" coincide at the centre.
struct Craniotomy {
  Eigen::Vector3d direction{-35.0, -33.0, 16.0};  ///< outward axis from the brain centre (LPS, any length); default: over the default tumour
  double radiusMm = 30.0;                         ///< radius of the opening, mm (> 0)
  double depthMm = 8.0;                           ///< cortex sinking at the centre, mm (≥ 0)
};

/// Small rigid motion of the whole brain: x ↦ R (x − b) + b + t, b = kPhantomBrainCentre.
/// It is imposed on the brainstem's lower end and added to the cortex displacement; the
/// registration model fixes the brainstem (assumes this motion is 0), so it is a known,
/// bounded model error of the registration.
struct RigidMotion {
  Eigen::Vector3d rotationDeg = Eigen::Vector3d::Zero();    ///< rotation vector (axis × angle), degrees
  Eigen::Vector3d translationMm = Eigen::Vector3d::Zero();  ///< translation, mm
};

/// The truth model: finer than registration's (5 mm), Ogden per label, skull contact.
struct TruthModelOptions {
  double meshSizeMm = 3.0;          ///< CGAL cell size of the brain mesh (labels 1–4), mm
  double parenchymaE = 1200.0;      ///< Ogden small-strain Young's modulus of parenchyma and brainstem, Pa
  double tumourE = 3600.0;          ///< tumour: 3× stiffer than parenchyma, Pa
  double ventricleE = 150.0;        ///< ventricles: soft, Pa
  double poisson = 0.49;            ///< ν of parenchyma, brainstem and tumour (nearly incompressible)
  double ventriclePoisson = 0.3;    ///< ν of the ventricles: compressible (CSF can drain), so volume lost under the craniotomy can go there
  double alpha = -4.7;              ///< Ogden exponent of every label
  double toleranceMm = 0.002;       ///< dynamic-relaxation error bound, mm (tight: truth)
  int maxIterations = 200000;       ///< dynamic-relaxation step budget
  bool skullContact = true;         ///< frictionless contact of the other exterior nodes with the preop brain outline
  double brainstemEndMm = 4.0;      ///< brainstem exterior nodes within this height of its lowest node get the rigid motion, mm
  int threads = 0;                  ///< OpenMP threads (0 = automatic)
  bool verbose = false;             ///< solver progress on stderr
};

/// Degradation of the intraop T1 (low-field iMRI): thick slices, more noise, partial FOV.
/// The intraop grid has the preop direction, the preop spacing in-plane and sliceSpacingMm
/// along sliceAxis; it covers a box of fovMm (along the grid axes) centred on
/// kPhantomBrainCentre + fovShiftMm · a, clipped to the preop grid.
struct IntraopImagingOptions {
  int sliceAxis = 2;                              ///< grid axis (0, 1, 2) across the slices
  double sliceSpacingMm = 2.5;                    ///< slice thickness = spacing, mm (≥ preop spacing)
  Eigen::Vector3d fovMm{150.0, 160.0, 120.0};     ///< field of view along the grid axes, mm
  double fovShiftMm = 10.0;                       ///< FOV centre moved from the brain centre towards the craniotomy, mm
  double noiseSigma = 50.0;                       ///< additive Gaussian noise after slice averaging (preop: 20)
};

/// Everything makeIntraopCase needs beside the preop case.
struct IntraopOptions {
  std::string preset = "default";   ///< name recorded in case.json
  Craniotomy craniotomy;            ///< opening and cortex load
  RigidMotion rigid;                ///< whole-brain rigid motion
  TruthModelOptions model;          ///< truth solve
  IntraopImagingOptions imaging;    ///< intraop scan
  int landmarkCount = 10;           ///< landmark pairs inside the brain (≥ 1)
  std::uint64_t seed = 1;           ///< landmarks and intraop noise
};

/// Throws InputError naming the option ("IntraopOptions.craniotomy.radiusMm", ...) on
/// non-finite or out-of-range values.
void validateIntraopOptions(const IntraopOptions& options);

}  // namespace brainshift
