#include "worker/sim/replay/scene.h"

#include <Eigen/Geometry>
#include <LinearMath/btConvexHullComputer.h>

#include "worker/sim/molecube_shape.h"

namespace molecube::replay {

namespace {

// The faces of the convex hull of `points`, fanned into triangles, and the
// faces themselves.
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

}  // namespace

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
      v += part.module_centre;
    PartMesh mesh;
    mesh.group = part.group;
    mesh.colour = part.kind == sim::PartKind::kPassiveCube ? kPassiveColour
                  : part.kind == sim::PartKind::kPlusHalf  ? kPlusHalfColour
                                                           : kMinusHalfColour;
    BuildHull(vertices, &mesh);
    meshes.push_back(std::move(mesh));
  }
  return meshes;
}

}  // namespace molecube::replay
