#pragma once
// Writes the intraop half of a synthetic case beside its preop half.
#include <filesystem>

#include "intraop_case.h"

namespace brainshift {

/// Writes into `dir` (the preop case directory; created if missing), each file atomically:
///   intraop_t1.nrrd                    degraded intraop T1 (thick slices, noise, partial FOV)
///   intraop_labels.nrrd / .seg.nrrd    intraop labelmap on the same grid
///   exposed_cortex.vtp                 deformed cortex inside the craniotomy (SPACE = LPS)
///   truth/displacement_field.nrrd/.h5  true resampling field on the intraop grid
///   truth/cog.json                     structure centres of gravity (mesh and labelmap), volumes
///   truth/preop_landmarks.mrk.json     landmarks at their preop positions (LPS)
///   truth/intraop_landmarks.mrk.json   the same labels at their true intraop positions
///   truth/truth_mesh.vtu               truth mesh with point data "displacement"
///   truth/truth_solve.json             truth model and solver report
/// and adds an "intraop" section to case.json (preset, craniotomy, depth, rigid motion,
/// evidence and truth file names). Registration must read only the evidence files.
void writeIntraopCase(const IntraopCase& intraop, const std::filesystem::path& dir);

}  // namespace brainshift
