#pragma once
// Structures by role, not by number: which label values of a preop segmentation are the
// brain, the tumour, the ventricles and the fixed (brainstem) end. The roles come from the
// labels' names (a .seg.nrrd's segment names, a colour table, or a built-in table) and from
// explicit lists, which override the names (docs/register.md, "Label roles").
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/image_grid.h"

namespace brainshift {

/// What a structure is to the model.
enum class LabelRole {
  Brain,       ///< parenchyma: meshed, the parenchyma's law (required)
  Tumour,      ///< meshed, the parenchyma's law made stiffer; the figures pass through it
  Ventricles,  ///< meshed, soft and compressible (or voids)
  Fixed,       ///< meshed; its inferior end is fixed (brainstem, spinal end)
  Outside,     ///< not meshed (skull, CSF outside the brain, background)
};

const char* roleName(LabelRole r);

/// The role a structure name implies: keywords matched case-insensitively, separators ignored
/// (tumour: tumor, tumour, lesion, glioma, ...; ventricles: ventricle, vent, choroid;
/// outside: csf, skull, bone, scalp, skin, background, unknown, ...; fixed: brainstem,
/// brain stem, pons, medulla, spinal; brain: brain, parenchyma, cortex, white/grey matter,
/// cerebrum, cerebellum, thalamus, ...; checked in this order). An unrecognised name is
/// Outside.
LabelRole roleOfName(const std::string& name);

/// How strongly a segment of this name claims a voxel it shares with others (flattening
/// overlapping segments, readSegmentation): tumour 4, ventricles 3, fixed end 2, brain 1,
/// outside 0.
int rolePriority(const std::string& name);

/// A built-in table of names: "brainshift" (the synthetic phantom's: 1 parenchyma,
/// 2 ventricles, 3 tumour, 4 brainstem, 5 csf, 6 skull) or "freesurfer" (FreeSurfer aseg / aparc+aseg /
/// SynthSeg values and names). Empty for another name.
std::map<Label, std::string> builtinLabelTable(const std::string& name);

/// The names of the label values: `table` (a built-in table's name or a colour table file)
/// when given, else `segmentNames` (a .seg.nrrd's own) when there are any, else the built-in
/// "brainshift" table. `source` (optional) receives where they came from, for reports.
/// Throws InputError naming `tableOption` for a table that is neither built in nor a file.
std::map<Label, std::string> labelNames(const std::string& table, const std::map<Label, std::string>& segmentNames,
                                       const std::string& labelFile, const std::string& tableOption,
                                       std::string* source = nullptr);

/// How the roles are chosen.
struct LabelRoleOptions {
  /// Names of the label values: a built-in table ("brainshift", "freesurfer"), or a colour
  /// table file (.ctbl, FreeSurfer LUT .txt). Empty: a .seg.nrrd labelmap's segment names,
  /// else "brainshift".
  std::string table;
  /// Explicit label lists per role; they replace what the names say (an empty list: no
  /// structure of that role). A label a tumour, ventricle or fixed-end list leaves out of the
  /// role its name gave it is brain, unless `brain` is listed too: then every label outside
  /// the lists is outside. Every label listed must be in the labelmap.
  std::optional<std::vector<Label>> brain, tumour, ventricles, fixed;
  /// How messages name each choice (the CLI's flags; a scene sets its keys).
  struct Names {
    std::string table = "--label-table", brain = "--brain-labels", tumour = "--tumour-labels",
                ventricles = "--ventricle-labels", fixed = "--fixed-labels";
    const std::string& of(LabelRole r) const;  ///< the list option of a meshed role
  } names;
};

/// The roles resolved against one labelmap.
struct LabelPlan {
  std::vector<Label> brain, tumour, ventricles, fixed;  ///< present label values of each role, ascending
  std::vector<Label> outside;                           ///< present non-zero labels not meshed
  std::map<Label, std::string> names;                   ///< name of every present non-zero label
  std::string source;                                   ///< where the names came from, for the report
  std::vector<std::string> notes;                       ///< missing optional roles, unrecognised names

  std::vector<Label> meshed() const;  ///< brain, tumour, ventricles and fixed labels, ascending
  LabelRole roleOf(Label l) const;
};

/// Resolves `o` against the labelmap read from `labelFile` whose voxel counts per value are
/// `counts` (labelVoxelCounts). `segmentNames`: the file's own segment names
/// (readSegmentation; empty for a plain labelmap). Throws InputError naming the file and the role or option: no
/// brain label, an explicitly listed label absent or in two roles, an unknown table.
LabelPlan resolveLabelRoles(const LabelRoleOptions& o, const std::map<Label, std::size_t>& counts,
                            const std::map<Label, std::string>& segmentNames, const std::filesystem::path& labelFile);

}  // namespace brainshift
