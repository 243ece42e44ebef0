#include "pipeline/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/input_file.h"
#include "core/thread_count.h"
#include "fem/newton_solver.h"
#include "materials/parameter_check.h"
#include "pipeline/json_reader.h"
#include "pipeline/scene_parts.h"
#include "report/tsv_table.h"

namespace brainshift {
namespace {

namespace fs = std::filesystem;

// The number (integer) at `key`, or `fallback`; one below 0 fails with "must be ≥ 0" and
// `meaning` (e.g. " (0: automatic)").
double nonNegativeNumber(JsonObject& o, const std::string& key, double fallback, const std::string& meaning = "") {
  const double x = o.number(key, fallback);
  if (!(x >= 0)) o.fail(key, "must be ≥ 0" + meaning);
  return x;
}
int nonNegativeInteger(JsonObject& o, const std::string& key, int fallback, const std::string& meaning = "") {
  const int n = o.integer(key, fallback);
  if (n < 0) o.fail(key, "must be ≥ 0" + meaning);
  return n;
}

fs::path resolvePath(const fs::path& base, const std::string& p) {
  const fs::path path(p);
  return path.is_absolute() ? path : (base / path).lexically_normal();
}

fs::path existingFile(JsonObject& o, const std::string& key, const fs::path& base) {
  const fs::path p = resolvePath(base, o.string(key));
  if (const std::string why = inputFileProblem(p); !why.empty()) o.fail(key, why);
  return p;
}

// Material constructors validate their own parameters; prefix the scene key path.
template <class Make>
Material makeMaterial(const std::string& where, Make make) {
  try {
    return make();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
}

// κ from the initial shear modulus and ν (E = 2μ(1+ν)), with the materials layer's ν check.
double kappaFromShear(const char* model, double mu, double nu) {
  detail::requirePoisson(model, nu);
  return detail::bulkModulus(2 * mu * (1 + nu), nu);
}

NodeSelector parseSelector(const nlohmann::json& j, const std::string& where, const fs::path& base) {
  NodeSelector s;
  s.where = where;
  if (j.is_string()) {
    if (j.get<std::string>() != "all") throw InputError(where + ": expected a selector object or \"all\"");
    s.kind = NodeSelector::Kind::All;
    return s;
  }
  JsonObject o(j, where);
  static const char* kinds[] = {"surface", "label", "box", "sphere", "plane", "file", "all_of", "any_of"};
  int found = 0;
  for (const char* k : kinds) found += o.has(k);
  if (found != 1)
    throw InputError(where + ": a selector needs exactly one of surface, label, box, sphere, plane, file, all_of, any_of");
  if (o.has("surface")) {
    const auto ab = o.integers("surface");
    if (ab.size() != 2) o.fail("surface", "expected [label, label] (0 = exterior)");
    s.kind = NodeSelector::Kind::Surface, s.a = ab[0], s.b = ab[1];
  } else if (o.has("label")) {
    s.kind = NodeSelector::Kind::Label, s.a = o.integer("label");
  } else if (o.has("box")) {
    JsonObject b(o.value("box"), o.path("box"));
    s.kind = NodeSelector::Kind::Box, s.p = b.vector3("min"), s.q = b.vector3("max");
    if (!(s.p.array() <= s.q.array()).all()) b.fail("max", "must be ≥ min on every axis");
    b.done();
  } else if (o.has("sphere")) {
    JsonObject b(o.value("sphere"), o.path("sphere"));
    s.kind = NodeSelector::Kind::Sphere, s.p = b.vector3("centre"), s.radius = b.number("radius_mm");
    if (!(s.radius > 0)) b.fail("radius_mm", "must be > 0");
    b.done();
  } else if (o.has("plane")) {
    JsonObject b(o.value("plane"), o.path("plane"));
    s.kind = NodeSelector::Kind::Plane, s.p = b.vector3("point"), s.q = b.vector3("normal");
    if (!(s.q.norm() > 0)) b.fail("normal", "must be non-zero");
    b.done();
  } else if (o.has("file")) {
    s.kind = NodeSelector::Kind::File, s.file = existingFile(o, "file", base);
  } else {
    const std::string key = o.has("all_of") ? "all_of" : "any_of";
    s.kind = key == "all_of" ? NodeSelector::Kind::AllOf : NodeSelector::Kind::AnyOf;
    const auto& arr = o.value(key);
    if (!arr.is_array() || arr.empty()) o.fail(key, "expected a non-empty array of selectors");
    for (std::size_t i = 0; i < arr.size(); ++i)
      s.children.push_back(parseSelector(arr[i], o.path(key) + "[" + std::to_string(i) + "]", base));
  }
  if (o.has("except")) {
    const auto& arr = o.value("except");
    if (!arr.is_array()) o.fail("except", "expected an array of selectors");
    for (std::size_t i = 0; i < arr.size(); ++i)
      s.except.push_back(parseSelector(arr[i], o.path("except") + "[" + std::to_string(i) + "]", base));
  }
  o.done();
  return s;
}

SceneBoundaryCondition parseCondition(const nlohmann::json& j, const std::string& where, const fs::path& base) {
  JsonObject o(j, where);
  SceneBoundaryCondition c;
  c.where = where;
  const std::string type = o.string("type");
  using T = SceneBoundaryCondition::Type;
  auto nodes = [&] { return parseSelector(o.value("nodes"), o.path("nodes"), base); };
  if (type == "fixed") {
    c.type = T::Fixed, c.nodes = nodes();
  } else if (type == "displacement") {
    c.type = T::Displacement, c.nodes = nodes(), c.value = o.vector3("displacement_mm");
  } else if (type == "displacement_file") {
    c.type = T::DisplacementFile, c.file = existingFile(o, "file", base);
  } else if (type == "force") {
    c.type = T::Force, c.nodes = nodes(), c.value = o.vector3("force_N");
  } else if (type == "pressure") {
    c.type = T::Pressure;
    const auto ab = o.integers("surface");
    if (ab.size() != 2) o.fail("surface", "expected [label, label] (0 = exterior)");
    c.surfaceA = ab[0], c.surfaceB = ab[1], c.pressure = o.number("pressure_Pa");
  } else if (type == "gravity") {
    c.type = T::Gravity, c.value = o.vector3("acceleration_mm_s2");
  } else if (type == "contact") {
    c.type = T::Contact, c.nodes = nodes();
    if (o.has("surface_file") == o.has("surface"))
      o.fail("surface_file", "give exactly one of surface_file (a closed surface model) or surface: \"mesh_exterior\"");
    if (o.has("surface_file")) {
      c.file = existingFile(o, "surface_file", base);
    } else if (o.string("surface") != "mesh_exterior") {
      o.fail("surface", "the only built-in surface is \"mesh_exterior\" (the preop outline of the mesh)");
    }
    const std::string model = o.string("surface_model", "faceted");
    if (model != "faceted" && model != "smoothed") o.fail("surface_model", "'faceted' or 'smoothed', not '" + model + "'");
    c.smoothed = model == "smoothed";
    if (o.has("spacing_mm")) {
      if (!c.smoothed) o.fail("spacing_mm", "only with \"surface_model\": \"smoothed\"");
      c.spacingMm = o.number("spacing_mm");
      if (!(c.spacingMm > 0) || !std::isfinite(c.spacingMm)) o.fail("spacing_mm", "must be > 0");
    }
  } else {
    o.fail("type", "unknown boundary condition '" + type +
                       "' (fixed, displacement, displacement_file, force, pressure, gravity, contact)");
  }
  o.done();
  return c;
}

}  // namespace

SceneMaterial parseSceneMaterial(const nlohmann::json& j, const std::string& where) {
  JsonObject o(j, where);
  SceneMaterial m;
  m.labels = o.integers("labels");
  if (m.labels.empty()) o.fail("labels", "at least one label");
  m.densityKgM3 = o.number("density_kg_m3", 1000.0);
  if (!(m.densityKgM3 > 0)) o.fail("density_kg_m3", "must be > 0");
  const std::string model = o.string("model");
  if (model == "neo-hookean") {
    const double E = o.number("E_Pa"), nu = o.number("nu");
    m.material = makeMaterial(where, [&] { return NeoHookean::fromYoungPoisson(E, nu); });
  } else if (model == "linear-elastic") {
    const double E = o.number("E_Pa"), nu = o.number("nu");
    m.material = makeMaterial(where, [&] { return LinearElastic::fromYoungPoisson(E, nu); });
  } else if (model == "bimodular") {
    const double Ec = o.number("E_compression_Pa", 1800.0), Et = o.number("E_extension_Pa", 900.0);
    const double nu = o.number("nu", 0.49);
    m.material = makeMaterial(where, [&] { return Bimodular::fromYoungPoisson(Ec, Et, nu); });
  } else if (model == "ogden") {
    const double nu = o.number("nu", 0.49);
    if (o.has("E_Pa")) {
      const double E = o.number("E_Pa"), alpha = o.number("alpha", -4.7);
      m.material = makeMaterial(where, [&] { return Ogden::fromYoungPoisson(E, alpha, nu); });
    } else {
      const auto mu = o.numbers("mu_Pa"), alpha = o.numbers("alpha");
      if (mu.size() != alpha.size()) o.fail("alpha", "needs one exponent per mu_Pa term");
      std::vector<OgdenTerm> terms;
      double mu0 = 0;
      for (std::size_t p = 0; p < mu.size(); ++p) terms.push_back({mu[p], alpha[p]}), mu0 += mu[p];
      m.material = makeMaterial(where, [&] { return Ogden(terms, kappaFromShear("Ogden", mu0, nu)); });
    }
  } else if (model == "ogden-viscoelastic") {
    const double nu = o.number("nu", 0.49);
    const OgdenViscoelastic seed;  // defaults: the seed's Table 1
    const double mu0 = o.number("mu0_Pa", seed.elastic.terms[0].mu);
    const double alpha = o.number("alpha", seed.elastic.terms[0].alpha);
    std::vector<double> g{0.450, 0.365}, tau{0.5, 50.0};
    if (o.has("g")) g = o.numbers("g");
    if (o.has("tau_s")) tau = o.numbers("tau_s");
    if (g.size() != tau.size()) o.fail("tau_s", "needs one time constant per g term");
    std::vector<PronyTerm> prony;
    for (std::size_t k = 0; k < g.size(); ++k) prony.push_back({g[k], tau[k]});
    m.material = makeMaterial(where, [&] {
      return OgdenViscoelastic(Ogden({{mu0, alpha}}, kappaFromShear("Ogden viscoelastic", mu0, nu)), prony);
    });
  } else {
    o.fail("model", "unknown model '" + model +
                        "' (neo-hookean, ogden, ogden-viscoelastic, bimodular, linear-elastic)");
  }
  o.done();
  return m;
}

std::map<Label, double> parseLabelSizes(JsonObject& o, const std::string& key, const std::string& what) {
  std::map<Label, double> out;
  if (!o.has(key)) return out;
  const auto& sizes = o.value(key);
  if (!sizes.is_object()) o.fail(key, "expected {\"label\": " + what + ", ...}");
  for (const auto& [k, v] : sizes.items()) {
    if (!v.is_number() || !(v.get<double>() > 0) || !std::isfinite(v.get<double>()))
      o.fail(key + "." + k, "expected a finite " + what + " > 0");
    int l = 0;
    try {
      l = std::stoi(k);
    } catch (const std::exception&) {
      o.fail(key + "." + k, "expected a label number as key");
    }
    if (l <= 0 || l > 65535) o.fail(key + "." + k, "label values are 1..65535");
    out[static_cast<Label>(l)] = v.get<double>();
  }
  return out;
}

std::vector<RefinementBall> parseRefinement(JsonObject& o, const std::string& key) {
  std::vector<RefinementBall> out;
  if (!o.has(key)) return out;
  const auto& balls = o.value(key);
  if (!balls.is_array()) o.fail(key, "expected an array of {centre_lps_mm, radius_mm, size_mm}");
  for (std::size_t i = 0; i < balls.size(); ++i) {
    JsonObject b(balls[i], o.path(key) + "[" + std::to_string(i) + "]");
    RefinementBall r;
    r.centreMm = b.vector3("centre_lps_mm");
    r.radiusMm = b.number("radius_mm");
    if (!(r.radiusMm > 0)) b.fail("radius_mm", "must be > 0");
    r.sizeMm = b.number("size_mm");
    if (!(r.sizeMm > 0)) b.fail("size_mm", "must be > 0");
    b.done();
    out.push_back(r);
  }
  return out;
}


Scene parseScene(const std::string& text, const fs::path& source) {
  const nlohmann::json j = parseJsonFile(text, source.string());
  const std::string file = source.string();
  const fs::path base = source.has_parent_path() ? fs::absolute(source).parent_path() : fs::current_path();
  JsonObject top(j, file);
  top.string("description", "");
  Scene s;
  s.source = source;

  JsonObject mesh(top.value("mesh"), top.path("mesh"));
  if (mesh.has("file") == mesh.has("labelmap")) mesh.fail("file", "give exactly one of file, labelmap");
  if (mesh.has("file")) {
    s.mesh.file = existingFile(mesh, "file", base);
  } else {
    s.mesh.labelmap = existingFile(mesh, "labelmap", base);
    auto& m = s.mesh.meshing;
    m.sizeMm = mesh.number("size_mm", m.sizeMm);
    if (!(m.sizeMm > 0)) mesh.fail("size_mm", "must be > 0");
    if (mesh.has("labels"))
      for (int l : mesh.integers("labels")) {
        if (l <= 0 || l > 65535) mesh.fail("labels", "label values are 1..65535");
        m.labels.push_back(static_cast<Label>(l));
      }
    m.labelSizeMm = parseLabelSizes(mesh, "label_size_mm");
    m.refine = parseRefinement(mesh, "refine");
    m.maxPredictedTets = mesh.number("max_tets", m.maxPredictedTets);
    if (!(m.maxPredictedTets >= 1)) mesh.fail("max_tets", "must be ≥ 1");
    m.names = {mesh.path("size_mm"), mesh.path("label_size_mm"), mesh.path("labels"), mesh.path("refine"),
               mesh.path("max_tets")};
  }
  mesh.done();

  const auto& mats = top.value("materials");
  if (!mats.is_array() || mats.empty()) top.fail("materials", "expected a non-empty array");
  std::set<int> seen;
  for (std::size_t i = 0; i < mats.size(); ++i) {
    const std::string where = top.path("materials") + "[" + std::to_string(i) + "]";
    s.materials.push_back(parseSceneMaterial(mats[i], where));
    for (int l : s.materials.back().labels)
      if (!seen.insert(l).second) throw InputError(where + ".labels: label " + std::to_string(l) + " already has a material");
  }

  const auto& bcs = top.value("boundary_conditions");
  if (!bcs.is_array()) top.fail("boundary_conditions", "expected an array");
  bool constrained = false;
  for (std::size_t i = 0; i < bcs.size(); ++i) {
    s.boundaryConditions.push_back(
        parseCondition(bcs[i], top.path("boundary_conditions") + "[" + std::to_string(i) + "]", base));
    const auto t = s.boundaryConditions.back().type;
    using T = SceneBoundaryCondition::Type;
    constrained |= t == T::Fixed || t == T::Displacement || t == T::DisplacementFile;
  }
  if (!constrained)
    top.fail("boundary_conditions", "no fixed or prescribed-displacement nodes: the body would float free");

  if (top.has("solver")) {
    JsonObject o(top.value("solver"), top.path("solver"));
    auto& v = s.solver;
    const std::string type = o.string("type", toString(v.type));
    if (type == "dynamic-relaxation") v.type = SolverKind::DynamicRelaxation;
    else if (type == "newton") v.type = SolverKind::Newton;
    else if (type == "explicit") v.type = SolverKind::Explicit;
    else o.fail("type", "unknown solver '" + type + "' (dynamic-relaxation, newton, explicit)");
    // A key of another solver would be ignored: name it instead of letting it look effective.
    using K = SolverKind;
    const std::pair<const char*, SolverKind> scoped[] = {
        {"tolerance_mm", K::DynamicRelaxation}, {"load_steps", K::Newton},     {"max_factor_gb", K::Newton},
        {"factor_threads", K::Newton},          {"linear_solver", K::Newton},  {"duration_s", K::Explicit},
        {"damping_per_s", K::Explicit},         {"ramp_shape", K::Explicit},   {"ramp_s", K::Explicit},
        {"ramp_rate_mm_s", K::Explicit},        {"mass_scale", K::Explicit},   {"history_interval_s", K::Explicit}};
    for (const auto& [key, kind] : scoped)
      if (v.type != kind && o.has(key))
        o.fail(key, std::string("applies to solver type '") + toString(kind) + "' only, not '" + toString(v.type) + "'");
    const std::string element = o.string("element", elementName(v.element));
    if (element == "averaged-pressure") v.element = TetFormulation::NodalAveragedPressure;
    else if (element == "linear") v.element = TetFormulation::Linear;
    else if (element == "quadratic") v.element = TetFormulation::Quadratic;
    else o.fail("element", "unknown element '" + element + "' (averaged-pressure, linear, quadratic)");
    v.toleranceMm = o.number("tolerance_mm", v.toleranceMm);
    if (!(v.toleranceMm > 0)) o.fail("tolerance_mm", "must be > 0");
    v.maxIterations = nonNegativeInteger(o, "max_iterations", v.maxIterations);
    v.loadSteps = nonNegativeInteger(o, "load_steps", v.loadSteps);
    v.maxFactorGb = nonNegativeNumber(o, "max_factor_gb", v.maxFactorGb, " (0: ¾ of the available memory)");
    v.factorThreads = nonNegativeInteger(o, "factor_threads", v.factorThreads, " (0: automatic)");
    checkedThreadCount(v.factorThreads, o.path("factor_threads"));
    const std::string linearSolver = o.string("linear_solver", "auto");
    if (!parseNewtonLinearSolver(linearSolver, v.linearSolver))
      o.fail("linear_solver", "unknown linear solver '" + linearSolver + "' (auto, direct, iterative)");
    v.durationS = nonNegativeNumber(o, "duration_s", v.durationS);
    if (v.type == SolverKind::Explicit && !(v.durationS > 0)) o.fail("duration_s", "explicit dynamics needs a duration > 0");
    v.dampingPerS = nonNegativeNumber(o, "damping_per_s", v.dampingPerS);
    const std::string rampShape = o.string("ramp_shape", "smooth");
    if (rampShape == "smooth") v.rampShape = TimeHistory::Shape::SmoothRamp;
    else if (rampShape == "linear") v.rampShape = TimeHistory::Shape::LinearRamp;
    else if (rampShape == "step") v.rampShape = TimeHistory::Shape::Constant;
    else o.fail("ramp_shape", "unknown ramp '" + rampShape + "' (smooth, linear, step)");
    v.rampS = nonNegativeNumber(o, "ramp_s", v.rampS);
    v.rampRateMmS = nonNegativeNumber(o, "ramp_rate_mm_s", v.rampRateMmS);
    if (v.rampRateMmS > 0 && v.rampShape != TimeHistory::Shape::LinearRamp) o.fail("ramp_rate_mm_s", "needs \"ramp_shape\": \"linear\"");
    if (v.rampRateMmS > 0 && v.rampS > 0) o.fail("ramp_rate_mm_s", "give either ramp_s or ramp_rate_mm_s, not both");
    v.massScale = o.number("mass_scale", v.massScale);
    if (!(v.massScale > 0)) o.fail("mass_scale", "must be > 0");
    v.historyIntervalS = nonNegativeNumber(o, "history_interval_s", v.historyIntervalS);
    v.threads = nonNegativeInteger(o, "threads", v.threads);
    checkedThreadCount(v.threads, o.path("threads"));
    o.done();
  }
  if (top.has("outputs")) {
    JsonObject o(top.value("outputs"), top.path("outputs"));
    s.outputs.result = o.string("result", s.outputs.result);
    s.outputs.report = o.string("report", s.outputs.report);
    s.outputs.history = o.string("history", s.outputs.history);
    // Every output is a file of --out (the set is committed as one directory), and each
    // name is taken once: the history's schema sidecar is a file of its own.
    const std::vector<std::pair<std::string, std::string>> files = {
        {"result", s.outputs.result}, {"report", s.outputs.report}, {"history", s.outputs.history}};
    std::vector<std::pair<std::string, std::string>> taken;
    for (const auto& [key, name] : files) {
      if (key == "history" && name.empty()) continue;  // no history file
      const fs::path p(name);
      if (name.empty() || p.has_parent_path() || p.is_absolute() || name == "." || name == ".." || name[0] == '.')
        o.fail(key, "'" + name + "' must be a plain file name: outputs go into the --out directory");
      std::vector<std::string> mine = {name};
      if (key == "history") mine.push_back(schemaPathFor(p).string());
      for (const auto& m : mine)
        for (const auto& [otherKey, other] : taken)
          if (m == other) o.fail(key, "'" + m + "' is also outputs." + otherKey);
      for (const auto& m : mine) taken.push_back({key, m});
    }
    o.done();
  }
  top.done();
  return s;
}

Scene readScene(const fs::path& path) {
  std::ifstream in(path);
  if (!fs::is_regular_file(path) || !in) throw InputError("scene file not found or unreadable: " + path.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScene(ss.str(), path);
}

NodeSet resolveSelector(const NodeSelector& s, const TetMesh& mesh) {
  using K = NodeSelector::Kind;
  NodeSet out;
  switch (s.kind) {
    case K::All:
      for (int i = 0; i < mesh.nodeCount(); ++i) out.push_back(i);
      break;
    case K::Surface: out = nodesOnInterface(mesh, s.a, s.b); break;
    case K::Label: out = nodesOfLabel(mesh, s.a); break;
    case K::Box: out = nodesInBox(mesh, s.p, s.q); break;
    case K::Sphere: out = nodesInSphere(mesh, s.p, s.radius); break;
    case K::Plane: out = nodesOnPlaneSide(mesh, s.p, s.q.normalized()); break;
    case K::File: {
      const NodeDisplacements d = readNodeDisplacements(s.file, mesh.nodeCount());
      out = d.ids;
      std::sort(out.begin(), out.end());
      break;
    }
    case K::AllOf:
      out = resolveSelector(s.children[0], mesh);
      for (std::size_t i = 1; i < s.children.size(); ++i) out = intersectNodes(out, resolveSelector(s.children[i], mesh));
      break;
    case K::AnyOf:
      for (const auto& c : s.children) out = uniteNodes(out, resolveSelector(c, mesh));
      break;
  }
  for (const auto& e : s.except) out = subtractNodes(out, resolveSelector(e, mesh));
  if (out.empty()) throw InputError(s.where + ": selects no node of the mesh");
  return out;
}

SceneLoads resolveScene(const Scene& scene, const TetMesh& mesh) {
  std::set<int> meshLabels(mesh.labels.data(), mesh.labels.data() + mesh.labels.size());
  std::set<int> materialLabels;
  for (std::size_t i = 0; i < scene.materials.size(); ++i)
    for (int l : scene.materials[i].labels) {
      materialLabels.insert(l);
      if (!meshLabels.count(l))
        throw InputError(scene.source.string() + ": materials[" + std::to_string(i) + "].labels: label " +
                         std::to_string(l) + " is not in the mesh");
    }
  for (int l : meshLabels)
    if (!materialLabels.count(l))
      throw InputError(scene.source.string() + ": materials: mesh label " + std::to_string(l) + " has no material");

  SceneLoads L;
  L.nodalForce.setZero(3, mesh.nodeCount());
  std::map<int, std::pair<Eigen::Vector3d, std::string>> prescribed;  // node → (u, where)
  auto prescribe = [&](int node, const Eigen::Vector3d& u, const std::string& where) {
    auto [it, fresh] = prescribed.emplace(node, std::make_pair(u, where));
    if (!fresh)
      throw InputError(where + ": node " + std::to_string(node) + " is already prescribed by " + it->second.second);
  };
  using T = SceneBoundaryCondition::Type;
  std::map<int, std::string> fixedBy;
  for (const auto& c : scene.boundaryConditions) {
    std::ostringstream line;
    switch (c.type) {
      case T::Fixed: {
        const NodeSet n = resolveSelector(c.nodes, mesh);
        for (int i : n) fixedBy.emplace(i, c.where);
        L.fixed = uniteNodes(L.fixed, n);
        line << c.where << ": fixed " << n.size() << " nodes";
        break;
      }
      case T::Displacement: {
        const NodeSet n = resolveSelector(c.nodes, mesh);
        for (int i : n) prescribe(i, c.value, c.where);
        line << c.where << ": displacement (" << c.value.transpose() << ") mm on " << n.size() << " nodes";
        break;
      }
      case T::DisplacementFile: {
        const NodeDisplacements d = readNodeDisplacements(c.file, mesh.nodeCount());
        for (std::size_t k = 0; k < d.ids.size(); ++k) prescribe(d.ids[k], d.u.col(static_cast<Eigen::Index>(k)), c.where);
        line << c.where << ": displacements of " << d.ids.size() << " nodes from " << c.file.string();
        break;
      }
      case T::Force: {
        const NodeSet n = resolveSelector(c.nodes, mesh);
        const Eigen::Vector3d perNode = c.value * 1e6 / static_cast<double>(n.size());  // N → µN
        for (int i : n) L.nodalForce.col(i) += perNode;
        line << c.where << ": force (" << c.value.transpose() << ") N over " << n.size() << " nodes";
        break;
      }
      case T::Pressure: {
        // Facets a|b push into label a: as stored (owned by a) with +p, reversed with −p.
        std::vector<int> owned, reversed;
        for (Eigen::Index f = 0; f < mesh.facets.cols(); ++f) {
          const int l0 = mesh.facetLabels(0, f), l1 = mesh.facetLabels(1, f);
          if (l0 == c.surfaceA && l1 == c.surfaceB) owned.push_back(static_cast<int>(f));
          else if (l0 == c.surfaceB && l1 == c.surfaceA) reversed.push_back(static_cast<int>(f));
        }
        if (owned.empty() && reversed.empty())
          throw InputError(c.where + ".surface: no facets between labels " + std::to_string(c.surfaceA) + " and " +
                           std::to_string(c.surfaceB));
        if (!owned.empty()) L.pressures.push_back({owned, c.pressure});
        if (!reversed.empty()) L.pressures.push_back({reversed, -c.pressure});
        line << c.where << ": pressure " << c.pressure << " Pa on " << owned.size() + reversed.size()
             << " facets (dead load, reference configuration)";
        break;
      }
      case T::Gravity:
        L.gravity += c.value;
        line << c.where << ": gravity (" << c.value.transpose() << ") mm/s^2";
        break;
      case T::Contact: {
        const NodeSet n = resolveSelector(c.nodes, mesh);
        const bool exterior = c.file.empty();
        if (L.hasContact && (exterior != L.contactMeshExterior || L.contactSurface != c.file ||
                             c.smoothed != L.contactSmoothed || (c.smoothed && c.spacingMm != L.contactSpacingMm)))
          throw InputError(c.where + ": only one rigid contact surface per scene (same file, surface_model and spacing_mm)");
        L.hasContact = true;
        L.contactMeshExterior = exterior;
        L.contactSurface = c.file;
        L.contactSmoothed = c.smoothed;
        L.contactSpacingMm = c.spacingMm;
        L.contactNodes = uniteNodes(L.contactNodes, n);
        line << c.where << ": frictionless contact of " << n.size() << " nodes with "
             << (exterior ? std::string("the mesh exterior (preop outline)") : c.file.string());
        if (c.smoothed) line << ", smoothed (B-spline of its distance, spacing " << c.spacingMm << " mm)";
        break;
      }
    }
    L.summary.push_back(line.str());
  }
  for (const auto& [node, uw] : prescribed) {
    if (auto it = fixedBy.find(node); it != fixedBy.end())
      throw InputError(uw.second + ": node " + std::to_string(node) + " is also fixed by " + it->second);
    L.prescribedIds.push_back(node);
  }
  L.prescribedU.resize(3, static_cast<Eigen::Index>(L.prescribedIds.size()));
  for (std::size_t k = 0; k < L.prescribedIds.size(); ++k)
    L.prescribedU.col(static_cast<Eigen::Index>(k)) = prescribed.at(L.prescribedIds[k]).first;
  // Contact is only meaningful on nodes that are free to move.
  L.contactNodes = subtractNodes(L.contactNodes, L.fixed);
  L.contactNodes = subtractNodes(L.contactNodes, NodeSet(L.prescribedIds.begin(), L.prescribedIds.end()));
  return L;
}

}  // namespace brainshift
