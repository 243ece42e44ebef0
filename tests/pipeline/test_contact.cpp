// Frictionless rigid contact in dynamic relaxation: a block pushed 3 mm toward a rigid wall
// 1 mm away stops at the wall, slides freely along it, and the wall pushes only normally.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>

#include "fem/box_mesh.h"
#include "fem/dynamic_relaxation.h"
#include "fem/fe_model.h"
#include "fem/newton_solver.h"
#include "fem/smoothed_surface.h"
#include "mesh/rigid_surface_aabb.h"
#include "pipeline/scene.h"
#include "pipeline/solve_job.h"

using namespace brainshift;

namespace {
// Closed outward box surface [lo, hi].
TriangleSurface boxSurface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleSurface s;
  s.V.resize(3, 8);
  for (int i = 0; i < 8; ++i)
    s.V.col(i) << ((i & 1) ? hi.x() : lo.x()), ((i >> 1) & 1 ? hi.y() : lo.y()), ((i >> 2) & 1 ? hi.z() : lo.z());
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  s.F.resize(3, 12);
  for (int f = 0; f < 6; ++f) {
    s.F.col(2 * f) << q[f][0], q[f][1], q[f][2];
    s.F.col(2 * f + 1) << q[f][0], q[f][2], q[f][3];
  }
  return s;
}
}  // namespace

// A 10 mm block pushed 3 mm along x (its x = 0 face prescribed) into a rigid wall at x = 11;
// its x = 10 face is in contact.
struct WallScene {
  TetMesh mesh = [] {
    BoxMeshOptions bo;
    bo.nx = bo.ny = bo.nz = 4;
    return boxMesh(bo);  // [0, 10]³
  }();
  FeModel model{mesh, {{1, NeoHookean::fromYoungPoisson(3000, 0.45), 1e-3}}};
  std::unique_ptr<RigidSurface> wall = makeRigidSurface(boxSurface({-5, -5, -5}, {11, 15, 15}));
  BoundaryConditions bc;
  std::vector<int> face;
  WallScene() {
    for (int i = 0; i < mesh.nodeCount(); ++i) {
      if (mesh.X(0, i) < 1e-9) bc.prescribed.push_back({i, Eigen::Vector3d(3, 0, 0), {true, true, true}});
      if (mesh.X(0, i) > 10 - 1e-9) face.push_back(i);
    }
  }
};

TEST(Contact, BlockStopsAtARigidWallAndSlidesFreely) {
  const WallScene w;
  const TetMesh& mesh = w.mesh;
  const FeModel& model = w.model;
  const auto& bc = w.bc;
  const auto& face = w.face;
  const auto* wall = w.wall.get();
  DynamicRelaxationOptions o;
  o.tolerance = 1e-5;
  o.contact = {wall, face, {}};
  Eigen::Matrix3Xd u;
  const SolveReport r = solveDynamicRelaxation(model, bc, u, o);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  const Eigen::Matrix3Xd x = mesh.X + u;
  EXPECT_LE(x.row(0).maxCoeff(), 11 + 1e-9) << "a node went through the wall";
  for (int i : face) EXPECT_NEAR(x(0, i), 11.0, 1e-6) << "contact node " << i << " not on the wall";
  // Frictionless: the contact face expands laterally (Poisson) by sliding along the wall...
  double yMin = 1e9, yMax = -1e9;
  for (int i : face) yMin = std::min(yMin, x(1, i)), yMax = std::max(yMax, x(1, i));
  EXPECT_GT(yMax - yMin, 10.05);
  // ...and the wall's reaction (at equilibrium, the internal force of the contact nodes,
  // f_int = reaction) is normal to it and pushes back along −x.
  Eigen::Matrix3Xd f(3, model.nodeCount());
  ForceWorkspace ws = model.makeWorkspace();
  model.internalForce(u, f, ws);
  double normal = 0, tangential = 0;
  for (int i : face) normal += f(0, i), tangential = std::max(tangential, f.col(i).tail<2>().norm());
  EXPECT_LT(normal, 0);
  EXPECT_LT(tangential, 1e-3 * std::abs(normal)) << "tangential reaction " << tangential << " vs normal total " << normal;
}

// The same wall scene with Newton (augmented-Lagrangian contact) gives DR's answer.
TEST(Contact, NewtonMatchesDynamicRelaxationAtARigidWall) {
  const WallScene w;
  const TetMesh& mesh = w.mesh;
  const FeModel& model = w.model;
  const auto& bc = w.bc;
  const auto& face = w.face;
  const auto* wall = w.wall.get();
  DynamicRelaxationOptions o;
  o.tolerance = 1e-5;
  o.contact = {wall, face, {}};
  Eigen::Matrix3Xd ud, un;
  ASSERT_TRUE(solveDynamicRelaxation(model, bc, ud, o).converged());
  NewtonOptions no;
  no.contact = {wall, face, {}};
  const SolveReport rn = solveNewton(model, bc, un, no);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  const Eigen::Matrix3Xd x = mesh.X + un;
  EXPECT_LE(x.row(0).maxCoeff(), 11 + no.contactTolerance) << "a node went through the wall";
  for (int i : face) EXPECT_NEAR(x(0, i), 11.0, 1e-5) << "contact node " << i << " not on the wall";
  const double diff = (un - ud).colwise().norm().maxCoeff();
  std::printf("wall: Newton vs DR max nodal difference %.2e mm\n%s\n", diff, rn.message.c_str());
  EXPECT_LT(diff, o.tolerance);
}

// The smoothed stand-in for a faceted surface: around a box's edge the faceted normal jumps
// by 90°, the smoothed one turns continuously (Newton's contact needs that), and on the
// faces, away from the edge, both are the face normal.
TEST(Contact, SmoothedSurfaceTurnsContinuouslyWhereTheFacetsNormalJumps) {
  const std::unique_ptr<RigidSurface> box = makeRigidSurface(boxSurface({0, 0, 0}, {10, 10, 10}));
  SmoothedSurfaceOptions so;
  so.spacing = 0.5;
  const SmoothedSurface smooth(*box, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(10), so);
  double jumpFaceted = 0, jumpSmoothed = 0;
  Eigen::Vector3d lastF, lastS;
  // A quarter circle of radius 0.3 mm about the edge x = z = 10 (y = 5), outside the box.
  for (int deg = -30; deg <= 120; ++deg) {
    const double th = deg * M_PI / 180;
    const Eigen::Vector3d x(10 + 0.3 * std::cos(th), 5, 10 + 0.3 * std::sin(th));
    const Eigen::Vector3d nf = box->query(x).normal, ns = smooth.query(x).normal.normalized();
    if (deg > -30) {
      jumpFaceted = std::max(jumpFaceted, (nf - lastF).norm());
      jumpSmoothed = std::max(jumpSmoothed, (ns - lastS).norm());
    }
    lastF = nf;
    lastS = ns;
  }
  std::printf("normal change per 1° around the edge: faceted %.3f, smoothed %.3f\n", jumpFaceted, jumpSmoothed);
  EXPECT_GT(jumpFaceted, 0.5);   // the pseudo-normal: face, edge, face
  EXPECT_LT(jumpSmoothed, 0.1);  // 90° spread over ~2 spacings
  // Mid-face the two agree.
  const Eigen::Vector3d mid(10.2, 5, 5);
  EXPECT_LT((smooth.query(mid).normal - box->query(mid).normal).norm(), 1e-6);
  EXPECT_NEAR(smooth.query(mid).signedDistance, 0.2, 1e-6);
}

namespace {
// A UV sphere of radius r about c as an untagged (LPS) legacy .vtk file.
void writeSphereVtk(const std::filesystem::path& path, const Eigen::Vector3d& c, double r, int rings, int segments) {
  std::ofstream f(path);
  const int nv = 2 + (rings - 1) * segments;
  f << "# vtk DataFile Version 3.0\nsphere\nASCII\nDATASET POLYDATA\nPOINTS " << nv << " double\n";
  f.precision(17);
  f << c.x() << ' ' << c.y() << ' ' << c.z() + r << '\n';
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      f << c.x() + r * std::sin(th) * std::cos(ph) << ' ' << c.y() + r * std::sin(th) * std::sin(ph) << ' '
        << c.z() + r * std::cos(th) << '\n';
    }
  f << c.x() << ' ' << c.y() << ' ' << c.z() - r << '\n';
  const int nt = 2 * segments * (rings - 1);
  f << "POLYGONS " << nt << ' ' << 4 * nt << '\n';
  auto v = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };  // ring i = 1 … rings − 1
  for (int j = 0; j < segments; ++j) f << "3 0 " << v(1, j + 1) << ' ' << v(1, j) << '\n';
  for (int i = 1; i < rings - 1; ++i)
    for (int j = 0; j < segments; ++j) {
      f << "3 " << v(i, j) << ' ' << v(i, j + 1) << ' ' << v(i + 1, j + 1) << '\n';
      f << "3 " << v(i, j) << ' ' << v(i + 1, j + 1) << ' ' << v(i + 1, j) << '\n';
    }
  for (int j = 0; j < segments; ++j) f << "3 " << nv - 1 << ' ' << v(rings - 1, j) << ' ' << v(rings - 1, j + 1) << '\n';
}
}  // namespace

// A scene's contact with "surface_model": "smoothed" (sceneContact): the wall scene's block
// pushed 3 mm into a rigid sphere (radius 30 mm, 1 mm beyond the x = 10 face's centre, the
// face's corners 0.15 mm inside it), given as a faceted surface file. Newton converges on
// the smoothed sphere and gives DR's answer there; the contact nodes end on or inside the
// true sphere to within the smoothing's bias (s²/3R = 0.011 mm) and Newton's tolerance.
TEST(Contact, SceneSmoothedSphereNewtonMatchesDynamicRelaxation) {
  const WallScene w;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("brainshift_sphere_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const Eigen::Vector3d c(-19, 5, 5);
  const double R = 30;
  writeSphereVtk(dir / "sphere.vtk", c, R, 90, 180);
  SceneLoads loads;
  loads.hasContact = true;
  loads.contactNodes = w.face;
  loads.contactSurface = dir / "sphere.vtk";
  loads.contactSmoothed = true;
  loads.contactSpacingMm = 1.0;
  ContactConstraint contact;
  const std::unique_ptr<RigidSurface> surface = sceneContact(loads, w.mesh, 0, contact);
  std::filesystem::remove_all(dir);
  ASSERT_NE(surface, nullptr);
  ASSERT_EQ(contact.levels.size(), w.face.size());
  for (double level : contact.levels) EXPECT_EQ(level, 0.0);  // every face node starts inside the sphere

  Eigen::Matrix3Xd ud, un;
  NewtonOptions no;
  no.contact = contact;
  const SolveReport rn = solveNewton(w.model, w.bc, un, no);
  ASSERT_EQ(rn.status, SolveStatus::Converged) << rn.message;
  DynamicRelaxationOptions o;
  o.contact = contact;
  o.tolerance = 1e-4;
  const SolveReport rd = solveDynamicRelaxation(w.model, w.bc, ud, o);
  ASSERT_EQ(rd.status, SolveStatus::Converged) << rd.message;
  const double diff = (un - ud).colwise().norm().maxCoeff();
  // The approximating B-spline of the distance to a sphere of radius R sits s²/3R inside it
  // (tests/fem/test_smoothed_surface.cpp); the faceted sphere is up to R(1 − cos 1.42°) =
  // 0.0092 mm further in (its triangles' circumradius subtends 1.42°). On the faceted surface
  // the nodes would sit up to `bias` above the upper bound.
  const double bias = loads.contactSpacingMm * loads.contactSpacingMm / (3 * R);
  double lo = 1e9, hi = -1e9;
  for (int i : w.face) {
    const double gap = (w.mesh.X.col(i) + un.col(i) - c).norm() - (R - bias);
    lo = std::min(lo, gap), hi = std::max(hi, gap);
  }
  std::printf("sphere: Newton vs DR %.2e mm; contact nodes at R - s^2/3R %+.4f ... %+.4f mm\n%s\n", diff, lo, hi,
              rn.message.c_str());
  EXPECT_LT(diff, o.tolerance);  // Newton's own error is ~1e-8 mm (its penetration and |δu|)
  EXPECT_GT(lo, -0.0092) << "a face node is not pressed onto the sphere";
  EXPECT_LT(hi, 0.001 + no.contactTolerance) << "a face node is beyond the smoothed sphere";
}

// Scene contact of the block's nodes (all, or all but its x = 0 face) with its own exterior,
// smoothed at a 0.5 mm spacing.
static SceneLoads smoothedExteriorContact(const TetMesh& mesh, bool skipFaceX0) {
  SceneLoads loads;
  loads.hasContact = true;
  loads.contactMeshExterior = true;
  loads.contactSmoothed = true;
  loads.contactSpacingMm = 0.5;
  for (int i = 0; i < mesh.nodeCount(); ++i)
    if (!skipFaceX0 || mesh.X(0, i) > 1e-9) loads.contactNodes.push_back(i);
  return loads;
}

// Contact of every node with the mesh's own exterior, smoothed: the nodes on the outline
// keep their rest level (φ there, the smoothing's offset from the facets), every interior
// node gets level 0 — not its rest level, which would pin it in place (it could never move
// towards the outline).
TEST(Contact, SceneSmoothedMeshExteriorLevelsPinOnlyTheOutlineNodes) {
  const WallScene w;
  const SceneLoads loads = smoothedExteriorContact(w.mesh, false);
  ContactConstraint contact;
  const std::unique_ptr<RigidSurface> surface = sceneContact(loads, w.mesh, 0, contact);
  ASSERT_EQ(contact.levels.size(), loads.contactNodes.size());
  int outline = 0, interior = 0;
  for (std::size_t k = 0; k < contact.nodes.size(); ++k) {
    const Eigen::Vector3d x = w.mesh.X.col(contact.nodes[k]);
    const bool onOutline = (x.array() < 1e-9).any() || (x.array() > 10 - 1e-9).any();  // the box [0, 10]³
    if (onOutline) {
      ++outline;
      EXPECT_EQ(contact.levels[k], surface->query(x).signedDistance) << "outline node " << contact.nodes[k];
    } else {
      ++interior;
      EXPECT_EQ(contact.levels[k], 0.0) << "interior node " << contact.nodes[k] << " at " << x.transpose();
    }
  }
  EXPECT_EQ(outline, 98);  // 5³ nodes, 3³ inside
  EXPECT_EQ(interior, 27);
}

// A block squeezed 3 mm along x inside its own smoothed outline, every node but the pushed
// face in contact. The nodes on the box's edges are pressed outward onto the outline's
// rounded edges (s = 0.5 mm), whose curvature adds a sliding stiffness p κ far above the
// elements' own: with only the elements in the step, those nodes flipped across the edge
// every step (0.12 mm) and DR ran out of steps. With their masses raised for it
// (raiseContactMasses), DR converges, and to Newton's answer within its tolerance (from
// 1e-3 to 1e-6 mm: 5.5e-5, 1.6e-6, 1.2e-6, 5.4e-7 mm), in frictionless equilibrium: the
// pressed nodes' out-of-balance force is along the normal, pushing, the others' is ~0.
TEST(Contact, SceneSmoothedMeshExteriorSqueezedBlockConverges) {
  const WallScene w;
  const SceneLoads loads = smoothedExteriorContact(w.mesh, true);  // the pushed face is prescribed
  ContactConstraint contact;
  const std::unique_ptr<RigidSurface> surface = sceneContact(loads, w.mesh, 0, contact);
  DynamicRelaxationOptions o;
  o.tolerance = 1e-4;
  o.contact = contact;
  o.maxIterations = 20000;
  Eigen::Matrix3Xd u;
  const SolveReport r = solveDynamicRelaxation(w.model, w.bc, u, o);
  ASSERT_EQ(r.status, SolveStatus::Converged) << r.message;
  EXPECT_NE(r.message.find("contact masses raised"), std::string::npos) << r.message;
  Eigen::Matrix3Xd f(3, w.model.nodeCount());
  ForceWorkspace ws = w.model.makeWorkspace();
  w.model.internalForce(u, f, ws);
  double scale = 0;  // the largest reaction: the pushed face's, or the outline's on a node
  for (const auto& p : w.bc.prescribed) scale = std::max(scale, f.col(p.node).norm());
  for (std::size_t k = 0; k < contact.nodes.size(); ++k) {
    const int i = contact.nodes[k];
    const SurfaceQuery q = contactQuery(contact, static_cast<int>(k), w.mesh.X.col(i) + u.col(i));
    const Eigen::Vector3d net = -f.col(i), n = q.normal.normalized();  // no external load
    const bool pressed = q.signedDistance > -1e-6;
    EXPECT_GT(pressed ? net.dot(n) : 0.0, -1e-3 * scale) << "node " << i << " pulled off the surface";
    EXPECT_LT((pressed ? Eigen::Vector3d(net - net.dot(n) * n) : net).norm(), 1e-3 * scale)
        << "node " << i << (pressed ? ": tangential" : ": free") << " out-of-balance force";
  }
  NewtonOptions no;
  no.contact = contact;
  Eigen::Matrix3Xd un;
  const SolveReport rn = solveNewton(w.model, w.bc, un, no);
  ASSERT_TRUE(rn.converged()) << rn.message;
  EXPECT_LT((u - un).colwise().norm().maxCoeff(), o.tolerance) << r.message << "\n" << rn.message;
}
