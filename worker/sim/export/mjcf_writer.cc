// MJCF: the links as nested <body>s under a free joint, a hinge per
// molecube, an actuator per motor that is the project's motor model, the
// ground plane with the creature's friction, and the contact settings
// stated in a comment where MuJoCo's defaults are not the project's.
#include <algorithm>
#include <array>
#include <vector>

#include <fmt/format.h>

#include "worker/sim/export/export_formats.h"
#include "worker/sim/export/export_text.h"

namespace molecube::sim {

namespace {

using export_text::Num;
using export_text::Quat;
using export_text::Vec;

// The ground's contact points of a part: its hull's vertices, in its
// link's frame. MuJoCo 2.2 gives a mesh on a plane at most 3 contacts
// (maxplanemesh), which leaves a half lying on a face with a lopsided
// support, and the creature turns; the Bullet worlds touch the ground at
// every vertex of a part's hull (worker/sim/ground_contacts.cc), and so
// does the MJCF, with a small sphere at each.
std::vector<Eigen::Vector3d> GroundPoints(const ExportModel& model, const ExportGeometry& g) {
  std::vector<std::array<double, 3>> vertices;
  if (g.mesh < 0) {
    const double e = g.box_edge / 2;
    for (int corner = 0; corner < 8; ++corner)
      vertices.push_back({corner & 1 ? e : -e, corner & 2 ? e : -e, corner & 4 ? e : -e});
  } else {
    for (const auto& triangle : model.meshes[static_cast<size_t>(g.mesh)].triangles) {
      for (const Eigen::Vector3d& v : triangle)
        vertices.push_back({v.x(), v.y(), v.z()});
    }
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  std::vector<Eigen::Vector3d> points;
  for (const auto& v : vertices)
    points.push_back(g.pose * Eigen::Vector3d(v[0], v[1], v[2]));
  return points;
}

// The contact spheres' radius (m): small against a module, large against
// rounding.
constexpr double kGroundPointRadius = 1e-4;

void WriteBody(const ExportModel& model, int l, const std::vector<std::vector<int>>& children,
               int depth, std::string* out) {
  const ExportLink& link = model.links[static_cast<size_t>(l)];
  const std::string pad(static_cast<size_t>(2 * depth), ' ');
  const Eigen::Vector3d pos = link.parent_joint < 0
                                  ? link.origin
                                  : model.joints[static_cast<size_t>(link.parent_joint)].origin;
  *out += fmt::format("{}<body name=\"{}\" pos=\"{}\">\n", pad, link.name, Vec(pos));
  if (link.parent_joint < 0) {
    *out += fmt::format("{}  <freejoint name=\"root\"/>\n", pad);
  } else {
    const ExportJoint& joint = model.joints[static_cast<size_t>(link.parent_joint)];
    *out += fmt::format("{}  <joint name=\"{}\" type=\"hinge\" pos=\"0 0 0\" axis=\"{}\"/>\n", pad,
                        joint.name, Vec(joint.axis));
  }
  const Eigen::Matrix3d& I = link.inertia;
  *out += fmt::format("{}  <inertial pos=\"{}\" mass=\"{}\" fullinertia=\"{} {} {} {} {} {}\"/>\n",
                      pad, Vec(link.com), Num(link.mass), Num(I(0, 0)), Num(I(1, 1)), Num(I(2, 2)),
                      Num(I(0, 1)), Num(I(0, 2)), Num(I(1, 2)));
  for (const ExportGeometry& g : link.geometries) {
    const std::string shape =
        g.mesh < 0 ? fmt::format("type=\"box\" size=\"{0} {0} {0}\"", Num(g.box_edge / 2))
                   : fmt::format("type=\"mesh\" mesh=\"{}\"",
                                 model.meshes[static_cast<size_t>(g.mesh)].name);
    *out += fmt::format("{}  <geom name=\"{}\" {} pos=\"{}\" quat=\"{}\" rgba=\"{}\"/>\n", pad,
                        g.name, shape, Vec(g.pose.translation()), Quat(g.pose.linear()),
                        export_text::Rgba(g.rgba));
  }
  for (const ExportGeometry& g : link.geometries) {
    for (const Eigen::Vector3d& point : GroundPoints(model, g)) {
      *out += fmt::format("{}  <geom class=\"ground_point\" pos=\"{}\"/>\n", pad, Vec(point));
    }
  }
  for (const int child : children[static_cast<size_t>(l)])
    WriteBody(model, child, children, depth + 1, out);
  *out += fmt::format("{}</body>\n", pad);
}

const char* SolverName(MujocoSpec::Solver solver) {
  switch (solver) {
    case MujocoSpec::Solver::kCg:
      return "CG";
    case MujocoSpec::Solver::kPgs:
      return "PGS";
    case MujocoSpec::Solver::kNewton:
      break;
  }
  return "Newton";
}

}  // namespace

MjcfOptions ExportMjcfOptions(const SimConfig& config) {
  MjcfOptions options;
  if (config.representation.kind() == MujocoSpec::kKind)
    options.settings = config.representation.Get<MujocoSpec>();
  return options;
}

std::string WriteMjcf(const ExportModel& model, const std::string& mesh_dir,
                      const MjcfOptions& options) {
  const SimConfig& config = model.config;
  const MujocoSpec& settings = options.settings;
  const std::string cone = settings.cone == MujocoSpec::Cone::kElliptic ? "elliptic" : "pyramidal";
  std::vector<std::vector<int>> children(model.links.size());
  for (const ExportJoint& joint : model.joints)
    children[static_cast<size_t>(joint.parent_link)].push_back(joint.child_link);

  std::string out;
  out += fmt::format("<mujoco model=\"{}\">\n", model.name);
  out += fmt::format(
      "  <!-- A molecube-evo creature (docs/export.md) in its assembled pose: every joint at\n"
      "       angle 0, the lowest face {} m above the ground, before the rest phase. SI units.\n"
      "       Each body is a rigid group, framed at the joint to its parent with the world's\n"
      "       axes; each hinge's angle is the simulator's (the \"-\" half turning about the\n"
      "       axis relative to the \"+\" half).\n"
      "       The controller, its genes and its rate ({} Hz) are in the sidecar JSON.\n"
      "     Contacts: friction {} (Coulomb, in force) at every contact, the cone {} (the\n"
      "       simulator's is the Coulomb cone itself); restitution {} (MuJoCo's contacts are\n"
      "       inelastic at damping ratio 1); softness solref=\"{} {}\" (the MUJOCO "
      "representation's settings).\n"
      "       The ground touches each part at every vertex of its hull, as the simulator's\n"
      "       does: a 0.1 mm sphere at each (class ground_point, geom group 3), not the mesh,\n"
      "       which MuJoCo would give at most 3 contacts.\n"
      "       The parts collide as the simulator pairs them: {}.\n"
      "     Motors: {} -->\n",
      fmt::format("{:.4g}", model.clearance_m), Num(config.control.rate_hz), Num(model.friction),
      cone, Num(model.restitution), Num(settings.contact_time_constant_s),
      Num(settings.contact_damping_ratio),
      config.self_collision
          ? "each pair of parts in different links\n"
            "       whose modules are not directly joined (<contact><pair>; MuJoCo's own\n"
            "       filter would drop a link and its parent whole)"
          : "none with another (self_collision is off)",
      config.motor.model == MotorModel::kDcServo
          ? fmt::format(
                "a DC gearmotor each, torque = {0} (ctrl - qvel / {1}) N m\n"
                "       with ctrl the voltage fraction in [-1, 1]: the torque-speed line of\n"
                "       stall torque {0} N m and no-load speed {1} rad/s. The simulator's\n"
                "       servo closes a velocity loop on it (the sidecar's \"motor\").",
                Num(model.stall_torque_nm), Num(model.velocity_limit_rad_s))
          : fmt::format("a torque each, within {} N m (the simulator's VELOCITY_ROW\n"
                        "       motor is a solver row, which MJCF cannot state).",
                        Num(model.stall_torque_nm)));
  // Euler, MuJoCo's default (the MUJOCO world's servo is a constraint row,
  // which needs no implicit damping).
  out += fmt::format(
      "  <compiler angle=\"radian\"{} inertiafromgeom=\"false\"/>\n"
      "  <option timestep=\"{}\" gravity=\"{}\" integrator=\"Euler\" solver=\"{}\" "
      "iterations=\"{}\" tolerance=\"{}\" cone=\"{}\" impratio=\"{}\" "
      "noslip_iterations=\"{}\">\n    <flag multiccd=\"enable\"/>\n  </option>\n",
      mesh_dir.empty() ? "" : fmt::format(" meshdir=\"{}\"", mesh_dir), Num(config.PhysicsStepS()),
      Vec(model.gravity), SolverName(settings.solver), settings.iterations, Num(settings.tolerance),
      cone, Num(settings.impratio), settings.noslip_iterations);
  // Room for every part's contacts with the ground and the other parts
  // (MuJoCo 2.2 drops the contacts beyond its buffer, with a warning).
  size_t parts = 0;
  for (const ExportLink& link : model.links)
    parts += link.geometries.size();
  const size_t contacts = 100 + 16 * parts;
  out += fmt::format("  <size nconmax=\"{}\" njmax=\"{}\"/>\n", contacts, 4 * contacts);
  // MuJoCo's friction is (sliding, torsional, rolling), a pair's (sliding
  // twice, torsional, rolling twice); the simulator has Coulomb friction in
  // force only, so the others are 0 (condim 3 reads only the sliding ones).
  // The parts' shapes meet nothing by their contype and conaffinity: they
  // meet one another in the explicit pairs (<contact>), and the ground
  // only through their ground points (contype 2, hidden in geom group 3),
  // which meet the ground (conaffinity 2) and nothing else.
  out += fmt::format(
      "  <default>\n    <geom condim=\"3\" friction=\"{0} 0 0\" solref=\"{1} {2}\" contype=\"0\" "
      "conaffinity=\"0\"/>\n"
      // A pair's contact settings are its own, not its geoms' (MJCF).
      "    <pair condim=\"3\" friction=\"{0} {0} 0 0 0\" solref=\"{1} {2}\"/>\n"
      "    <default class=\"ground_point\">\n"
      "      <geom type=\"sphere\" size=\"{3}\" contype=\"2\" conaffinity=\"0\" group=\"3\" "
      "rgba=\"1 0 0 1\"/>\n"
      "    </default>\n  </default>\n",
      Num(model.friction), Num(settings.contact_time_constant_s),
      Num(settings.contact_damping_ratio), Num(kGroundPointRadius));
  out += "  <asset>\n";
  for (const ExportMesh& mesh : model.meshes)
    out += fmt::format("    <mesh name=\"{0}\" file=\"{0}.stl\"/>\n", mesh.name);
  out += "  </asset>\n  <worldbody>\n";
  out +=
      "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" conaffinity=\"2\" "
      "rgba=\"0.8 0.8 0.75 1\"/>\n";
  WriteBody(model, 0, children, 2, &out);
  out += "  </worldbody>\n";
  if (!model.colliding_parts.empty()) {
    out += "  <contact>\n";
    for (const auto& [a, b] : model.colliding_parts)
      out += fmt::format("    <pair geom1=\"{}\" geom2=\"{}\"/>\n", a, b);
    out += "  </contact>\n";
  }
  if (options.actuators && !model.joints.empty()) {
    out += "  <actuator>\n";
    const double t = model.stall_torque_nm;
    for (const ExportJoint& joint : model.joints) {
      if (config.motor.model == MotorModel::kDcServo) {
        out += fmt::format(
            "    <general name=\"{0}\" joint=\"{0}\" ctrllimited=\"true\" ctrlrange=\"-1 1\" "
            "gainprm=\"{1}\" biastype=\"affine\" biasprm=\"0 0 {2}\"/>\n",
            joint.name, Num(t), Num(-t / model.velocity_limit_rad_s));
      } else {
        out += fmt::format(
            "    <motor name=\"{0}\" joint=\"{0}\" ctrllimited=\"true\" ctrlrange=\"{1} {2}\"/>\n",
            joint.name, Num(-t), Num(t));
      }
    }
    out += "  </actuator>\n";
  }
  out += "</mujoco>\n";
  return out;
}

}  // namespace molecube::sim
