#include "pipeline/label_roles.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <set>

#include "core/error.h"
#include "image/label_table.h"

namespace brainshift {

namespace {

// Lower case without separators ("Left-Lateral-Ventricle" → "leftlateralventricle"), and the
// separated lower-case words.
struct NameForms {
  std::string compact;
  std::vector<std::string> words;
};

NameForms forms(const std::string& name) {
  NameForms f;
  std::string word;
  for (unsigned char c : name) {
    if (std::isalnum(c)) {
      f.compact += static_cast<char>(std::tolower(c));
      word += static_cast<char>(std::tolower(c));
    } else if (!word.empty()) {
      f.words.push_back(word);
      word.clear();
    }
  }
  if (!word.empty()) f.words.push_back(word);
  return f;
}

bool containsAny(const std::string& s, std::initializer_list<const char*> keys) {
  for (const char* k : keys)
    if (s.find(k) != std::string::npos) return true;
  return false;
}

bool hasWord(const NameForms& f, std::initializer_list<const char*> keys) {
  for (const auto& w : f.words)
    for (const char* k : keys)
      if (w == k) return true;
  return false;
}

// FreeSurfer's aseg values (FreeSurferColorLUT.txt names) that aseg, aparc+aseg and SynthSeg
// use, and the cortical parcels of aparc+aseg (1000–1035, 2000–2035).
std::map<Label, std::string> freesurferTable() {
  std::map<Label, std::string> t = {
      {2, "Left-Cerebral-White-Matter"},   {3, "Left-Cerebral-Cortex"},         {4, "Left-Lateral-Ventricle"},
      {5, "Left-Inf-Lat-Vent"},            {7, "Left-Cerebellum-White-Matter"}, {8, "Left-Cerebellum-Cortex"},
      {10, "Left-Thalamus"},               {11, "Left-Caudate"},                {12, "Left-Putamen"},
      {13, "Left-Pallidum"},               {14, "3rd-Ventricle"},               {15, "4th-Ventricle"},
      {16, "Brain-Stem"},                  {17, "Left-Hippocampus"},            {18, "Left-Amygdala"},
      {24, "CSF"},                         {26, "Left-Accumbens-area"},         {28, "Left-VentralDC"},
      {30, "Left-vessel"},                 {31, "Left-choroid-plexus"},         {41, "Right-Cerebral-White-Matter"},
      {42, "Right-Cerebral-Cortex"},       {43, "Right-Lateral-Ventricle"},     {44, "Right-Inf-Lat-Vent"},
      {46, "Right-Cerebellum-White-Matter"}, {47, "Right-Cerebellum-Cortex"},   {49, "Right-Thalamus"},
      {50, "Right-Caudate"},               {51, "Right-Putamen"},               {52, "Right-Pallidum"},
      {53, "Right-Hippocampus"},           {54, "Right-Amygdala"},              {58, "Right-Accumbens-area"},
      {60, "Right-VentralDC"},             {62, "Right-vessel"},                {63, "Right-choroid-plexus"},
      {72, "5th-Ventricle"},               {77, "WM-hypointensities"},          {78, "Left-WM-hypointensities"},
      {79, "Right-WM-hypointensities"},    {80, "non-WM-hypointensities"},      {85, "Optic-Chiasm"},
      {251, "CC_Posterior"},               {252, "CC_Mid_Posterior"},           {253, "CC_Central"},
      {254, "CC_Mid_Anterior"},            {255, "CC_Anterior"}};
  for (int k = 0; k <= 35; ++k) {
    t[static_cast<Label>(1000 + k)] = "ctx-lh-" + std::to_string(1000 + k);
    t[static_cast<Label>(2000 + k)] = "ctx-rh-" + std::to_string(2000 + k);
  }
  return t;
}

std::string joinLabels(const std::vector<Label>& v) {
  std::string s;
  for (Label l : v) s += (s.empty() ? "" : ", ") + std::to_string(l);
  return s;
}

// The role a name's keywords say; nothing for a name no keyword matches.
std::optional<LabelRole> matchRole(const std::string& name) {
  const NameForms f = forms(name);
  const std::string& s = f.compact;
  // Order matters: oedema ("peritumoral edema" is swollen brain) before "tumor", "ventricle"
  // before "csf", "cerebrospinal" before "spinal", "brain stem" before "brain", the eye's
  // globe and the temporalis muscle before "lobe" and "temporal".
  if (containsAny(s, {"edema", "oedema"})) return LabelRole::Brain;
  if (containsAny(s, {"tumor", "tumour", "lesion", "glioma", "glioblastoma", "meningioma", "metasta", "neoplasm",
                      "enhancing", "necro"}))
    return LabelRole::Tumour;
  if (containsAny(s, {"ventric", "choroid"}) || hasWord(f, {"vent", "ventricles"})) return LabelRole::Ventricles;
  if (containsAny(s, {"csf", "cerebrospinal"})) return LabelRole::Outside;
  if (containsAny(s, {"brainstem", "medulla", "pons", "midbrain", "spinal"})) return LabelRole::Fixed;
  if (containsAny(s, {"skull", "bone", "scalp", "skin", "background", "unknown", "dura", "muscle", "sinus", "globe",
                      "temporalis", "orbit"}) ||
      hasWord(f, {"air", "fat", "eye", "eyes"}))
    return LabelRole::Outside;
  if (containsAny(s, {"brain", "parenchyma", "cortex", "cortical", "matter", "cerebr", "cerebell", "thalam", "caudate",
                      "putamen", "pallid", "hippocamp", "amygdala", "accumbens", "ventraldc", "callosum", "hypointens",
                      "vessel", "optic", "oedema", "edema", "hemisphere", "lobe", "insula", "frontal", "temporal",
                      "parietal", "occipital", "basal", "ganglia"}) ||
      hasWord(f, {"ctx", "cc", "wm", "gm", "white", "grey", "gray"}))
    return LabelRole::Brain;
  return std::nullopt;
}

}  // namespace

const char* roleName(LabelRole r) {
  switch (r) {
    case LabelRole::Brain: return "brain";
    case LabelRole::Tumour: return "tumour";
    case LabelRole::Ventricles: return "ventricles";
    case LabelRole::Fixed: return "fixed end";
    case LabelRole::Outside: return "outside";
  }
  return "?";
}

LabelRole roleOfName(const std::string& name) { return matchRole(name).value_or(LabelRole::Outside); }

int rolePriority(const std::string& name) {
  switch (roleOfName(name)) {
    case LabelRole::Tumour: return 4;
    case LabelRole::Ventricles: return 3;
    case LabelRole::Fixed: return 2;
    case LabelRole::Brain: return 1;
    default: return 0;
  }
}

const std::string& LabelRoleOptions::Names::of(LabelRole r) const {
  switch (r) {
    case LabelRole::Tumour: return tumour;
    case LabelRole::Ventricles: return ventricles;
    case LabelRole::Fixed: return fixed;
    default: return brain;
  }
}

std::map<Label, std::string> builtinLabelTable(const std::string& name) {
  if (name == "brainshift")
    return {{1, "parenchyma"}, {2, "ventricles"}, {3, "tumour"}, {4, "brainstem"}, {5, "csf"}, {6, "skull"}};
  if (name == "freesurfer") return freesurferTable();
  return {};
}

std::map<Label, std::string> labelNames(const std::string& table, const std::map<Label, std::string>& segmentNames,
                                       const std::string& labelFile, const std::string& tableOption, std::string* source) {
  std::string from;
  std::map<Label, std::string> names;
  if (!table.empty()) {
    names = builtinLabelTable(table);
    if (!names.empty()) {
      from = "the built-in '" + table + "' label table";
    } else {
      if (!std::filesystem::exists(table))
        throw InputError(tableOption + " " + table +
                         ": neither a built-in label table ('brainshift', 'freesurfer') nor a colour table file");
      names = readColourTable(table);
      from = "the colour table " + table;
    }
  } else if (!segmentNames.empty()) {
    names = segmentNames;
    from = "the segment names of " + labelFile;
  } else {
    names = builtinLabelTable("brainshift");
    from = "the built-in 'brainshift' label table (1 parenchyma, 2 ventricles, 3 tumour, 4 brainstem)";
  }
  if (source) *source = from;
  return names;
}

std::vector<Label> LabelPlan::meshed() const {
  std::vector<Label> v = brain;
  v.insert(v.end(), tumour.begin(), tumour.end());
  v.insert(v.end(), ventricles.begin(), ventricles.end());
  v.insert(v.end(), fixed.begin(), fixed.end());
  std::sort(v.begin(), v.end());
  return v;
}

LabelRole LabelPlan::roleOf(Label l) const {
  auto in = [l](const std::vector<Label>& v) { return std::find(v.begin(), v.end(), l) != v.end(); };
  if (in(tumour)) return LabelRole::Tumour;
  if (in(ventricles)) return LabelRole::Ventricles;
  if (in(fixed)) return LabelRole::Fixed;
  if (in(brain)) return LabelRole::Brain;
  return LabelRole::Outside;
}

LabelPlan resolveLabelRoles(const LabelRoleOptions& o, const std::map<Label, std::size_t>& counts,
                            const std::map<Label, std::string>& segmentNames, const std::filesystem::path& labelFile) {
  const auto flag = [&o](LabelRole r) { return o.names.of(r); };
  const std::string file = labelFile.string();
  LabelPlan plan;
  const std::map<Label, std::string> table = labelNames(o.table, segmentNames, file, o.names.table, &plan.source);
  std::map<Label, LabelRole> role;
  std::map<Label, bool> unnamed, unknownName;  // for the notes, made once the lists are applied
  for (const auto& [l, n] : counts) {
    if (l == 0 || n == 0) continue;
    const auto it = table.find(l);
    plan.names[l] = it != table.end() ? it->second : "label" + std::to_string(l);
    const std::optional<LabelRole> r = it != table.end() ? matchRole(it->second) : std::nullopt;
    role[l] = r.value_or(LabelRole::Outside);
    unnamed[l] = it == table.end();
    unknownName[l] = it != table.end() && !r;
  }

  // Explicit lists replace the names' roles for the labels they list.
  std::map<Label, LabelRole> explicitRole;
  const std::pair<LabelRole, const std::optional<std::vector<Label>>*> lists[] = {
      {LabelRole::Brain, &o.brain}, {LabelRole::Tumour, &o.tumour}, {LabelRole::Ventricles, &o.ventricles},
      {LabelRole::Fixed, &o.fixed}};
  for (const auto& [r, list] : lists) {
    if (!list->has_value()) continue;
    // A list replaces the role: labels the names gave it and the list leaves out are brain
    // tissue without that role (a brain list leaves them outside: it says what is brain).
    const LabelRole dropped = r == LabelRole::Brain || o.brain ? LabelRole::Outside : LabelRole::Brain;
    for (auto& [l, lr] : role)
      if (lr == r && !explicitRole.count(l)) lr = dropped;
    for (Label l : **list) {
      const auto c = counts.find(l);
      if (l == 0 || c == counts.end() || c->second == 0)
        throw InputError(flag(r) + ": label " + std::to_string(l) + " is absent from " + file);
      if (const auto e = explicitRole.find(l); e != explicitRole.end() && e->second != r)
        throw InputError(flag(r) + ": label " + std::to_string(l) + " is also listed by " + flag(e->second));
      explicitRole[l] = r;
      role[l] = r;
    }
  }

  for (const auto& [l, r] : role) {
    if (r == LabelRole::Outside && !explicitRole.count(l) && (unnamed[l] || unknownName[l]))
      plan.notes.push_back("label " + std::to_string(l) + (unnamed[l] ? " of " + file + " is not in " + plan.source
                                                                      : " '" + plan.names[l] + "' of " + file +
                                                                            ": no role known for the name") +
                           ": not meshed (a role's flag meshes it; " + flag(LabelRole::Brain) + " must then list every brain label)");
    switch (r) {
      case LabelRole::Brain: plan.brain.push_back(l); break;
      case LabelRole::Tumour: plan.tumour.push_back(l); break;
      case LabelRole::Ventricles: plan.ventricles.push_back(l); break;
      case LabelRole::Fixed: plan.fixed.push_back(l); break;
      case LabelRole::Outside: plan.outside.push_back(l); break;
    }
  }
  if (plan.brain.empty())
    throw InputError(file + ": no label has the role brain (names from " + plan.source + "; present labels: " +
                     joinLabels([&] {
                       std::vector<Label> v;
                       for (const auto& [l, r] : role) v.push_back(l);
                       return v;
                     }()) +
                     "): name the parenchyma's labels with " + flag(LabelRole::Brain) + " or choose the right table");
  if (plan.tumour.empty()) plan.notes.push_back("no tumour label in " + file + ": no tumour is modelled or reported");
  if (plan.ventricles.empty()) plan.notes.push_back("no ventricle label in " + file + ": no ventricles are modelled");
  if (plan.fixed.empty())
    plan.notes.push_back("no fixed-end (brainstem) label in " + file + ": the inferior end of the whole mesh is fixed");
  return plan;
}

}  // namespace brainshift
