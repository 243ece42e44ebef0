#pragma once
// The names of the files `brainshift register` (and, its warp subset, `brainshift warp`)
// writes into the output directory: the stages name their files from here, and each job
// replaces the files of its own list (OutputStaging's `owned`), keeping every other file.
#include <array>

namespace brainshift::output_names {

inline constexpr const char* solveJson = "solve.json";                   ///< the solver's report
inline constexpr const char* warpedT1 = "warped_t1.nrrd";                ///< preop T1 warped
inline constexpr const char* warpedLabels = "warped_labels.nrrd";        ///< preop labels warped (labelmap)
inline constexpr const char* warpedSegmentation = "warped_labels.seg.nrrd";  ///< the same as a Slicer segmentation
inline constexpr const char* fieldH5 = "displacement_field.h5";          ///< resampling field, ITK HDF5 transform
inline constexpr const char* fieldNrrd = "displacement_field.nrrd";      ///< resampling field, vector NRRD
inline constexpr const char* modelingH5 = "displacement_field_modeling.h5";      ///< modelling field (preop grid), Slicer's inverse-field HDF5 transform
inline constexpr const char* modelingNrrd = "displacement_field_modeling.nrrd";  ///< modelling field (preop grid), vector NRRD
inline constexpr const char* meshPreop = "mesh_preop.vtu";               ///< mesh with point data displacement
inline constexpr const char* meshIntraop = "mesh_intraop.vtu";           ///< the mesh displaced
/// Base name of the report files (writeReport, report/report_tables.h).
inline constexpr const char* reportBase = "report";
/// The figures: axial and coronal T1 sections, coronal displacement section (in this order).
inline constexpr std::array<const char*, 3> figures = {"figure_axial.png", "figure_coronal.png",
                                                       "figure_displacement.png"};

/// The files `brainshift warp` writes (writeWarpOutputs, writeModelingField).
inline constexpr std::array<const char*, 7> warp = {warpedT1,  warpedLabels, warpedSegmentation, fieldH5,
                                                    fieldNrrd, modelingH5,   modelingNrrd};
/// The files writeReport may write under reportBase (`brainshift report`).
inline constexpr std::array<const char*, 11> report = {
    "report.json", "report.md", "report_structures.tsv", "report_structures.schema.tsv",
    "report_timings.tsv", "report_timings.schema.tsv", "report_landmarks.tsv", "report_landmarks.schema.tsv",
    "cog_preop.mrk.json", "cog_predicted.mrk.json", "cog_observed.mrk.json"};

/// Every file a registration may write. The report's are the names writeReport gives them
/// under reportBase (report_landmarks.* only with landmarks, cog_observed only with intraop
/// labels).
inline constexpr std::array<const char*, 24> registration = {
    solveJson,   warpedT1,    warpedLabels, warpedSegmentation,
    fieldH5,     fieldNrrd,   modelingH5,   modelingNrrd, meshPreop,    meshIntraop,
    "report.json", "report.md", "report_structures.tsv", "report_structures.schema.tsv",
    "report_timings.tsv", "report_timings.schema.tsv", "report_landmarks.tsv", "report_landmarks.schema.tsv",
    "cog_preop.mrk.json", "cog_predicted.mrk.json", "cog_observed.mrk.json",
    figures[0], figures[1], figures[2]};

}  // namespace brainshift::output_names
