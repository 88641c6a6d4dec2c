#include "worker/sim/replay/scene.h"

#include <algorithm>

#include <Eigen/Geometry>
#include <LinearMath/btConvexHullComputer.h>

#include "common/check.h"
#include "common/lattice.h"
#include "worker/sim/molecube_shape.h"

namespace molecube::replay {

void BuildHull(const std::vector<Eigen::Vector3d>& points, PartMesh* mesh) {
  std::vector<double> coords;
  for (const Eigen::Vector3d& p : points)
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
  btConvexHullComputer hull;
  hull.compute(coords.data(), 3 * sizeof(double), static_cast<int>(points.size()), 0, 0);
  auto at = [&](int v) {
    const btVector3& p = hull.vertices[v];
    return Eigen::Vector3d(p.x(), p.y(), p.z());
  };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points)
    centre += p / static_cast<double>(points.size());
  for (int f = 0; f < hull.faces.size(); ++f) {
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    std::vector<Eigen::Vector3d> polygon;
    const btConvexHullComputer::Edge* edge = first;
    do {
      polygon.push_back(at(edge->getSourceVertex()));
      edge = edge->getNextEdgeOfFace();
    } while (edge != first);
    mesh->faces.push_back(polygon);
    for (size_t i = 1; i + 1 < polygon.size(); ++i) {
      Triangle t{{polygon[0], polygon[i], polygon[i + 1]}, {}};
      t.normal = (polygon[i] - polygon[0]).cross(polygon[i + 1] - polygon[0]).normalized();
      if (t.normal.dot(polygon[0] - centre) < 0) {  // wind counter-clockwise seen from outside
        std::swap(t.corners[1], t.corners[2]);
        t.normal = -t.normal;
      }
      mesh->triangles.push_back(t);
    }
  }
}

std::vector<PartMesh> BuildMeshes(const sim::CreatureLayout& layout, double module_size) {
  std::vector<PartMesh> meshes;
  for (const sim::Part& part : layout.parts) {
    const int orientation = layout.orientation_of_module[static_cast<size_t>(part.module)];
    std::vector<Eigen::Vector3d> vertices =
        part.kind == sim::PartKind::kPassiveCube
            ? sim::CubeVertices(module_size)
            : sim::HalfVertices(orientation,
                                part.kind == sim::PartKind::kPlusHalf ? Half::kPlus : Half::kMinus,
                                module_size);
    for (Eigen::Vector3d& v : vertices)
      v = part.module_centre + part.axes * v;
    PartMesh mesh;
    mesh.group = part.group;
    mesh.colour = part.kind == sim::PartKind::kPassiveCube ? kPassiveColour
                  : part.kind == sim::PartKind::kPlusHalf  ? kPlusHalfColour
                                                           : kMinusHalfColour;
    // A scene's creatures alternate between full and pale colours, so that
    // two copies side by side can be told apart.
    if (layout.creatures.size() > 1 && CreatureOfModule(layout, part.module) % 2 == 1) {
      for (unsigned char& c : mesh.colour)
        c = static_cast<unsigned char>(c + (255 - c) * kPaleShare);
    }
    BuildHull(vertices, &mesh);
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

FaceSquare ConnectorSquare(const sim::CreatureLayout& layout,
                           const std::vector<Eigen::Vector3d>& box_sizes, const WeldFace& face,
                           double module_size) {
  // The square's half side: 0.6 of a module, beyond the face's edges, so
  // that between two welded faces pressed together it shows as a rim.
  constexpr double kHalfSide = 0.6;
  const IntVec3 d = FaceDirection(face.face);
  const Eigen::Vector3d lattice_normal(d[0], d[1], d[2]);
  // The two lattice axes across the face.
  const Eigen::Vector3d u =
      lattice_normal.x() != 0 ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d v = lattice_normal.cross(u);
  FaceSquare square;
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre, half_extent = Eigen::Vector3d::Constant(module_size / 2);
  if (face.block >= 0) {
    square.box = face.block;
    half_extent = box_sizes.at(static_cast<size_t>(face.block)) / 2;
    centre = lattice_normal.cwiseProduct(half_extent);
  } else {
    const auto found = std::find_if(layout.free_faces.begin(), layout.free_faces.end(),
                                    [&](const sim::FreeFace& f) {
                                      return f.module == face.module && f.face == face.face;
                                    });
    MOLECUBE_CHECK(found != layout.free_faces.end(), "module {} has no free face {}", face.module,
                   face.face);
    square.group = found->group;
    centre = found->centre;
    const sim::Part& part = layout.parts[static_cast<size_t>(
        layout.parts_of_module[static_cast<size_t>(face.module)][0])];
    axes = part.axes;
  }
  const Eigen::Vector3d a = axes * u * (2 * kHalfSide * u.cwiseAbs().dot(half_extent));
  const Eigen::Vector3d b = axes * v * (2 * kHalfSide * v.cwiseAbs().dot(half_extent));
  square.normal = axes * lattice_normal;
  square.corners = {centre - a - b, centre + a - b, centre + a + b, centre - a + b};
  return square;
}

}  // namespace molecube::replay
