// URDF: one <link> per rigid group, one continuous <joint> per molecube.
// URDF has no ground, gravity or friction of its own: the friction goes in
// <gazebo> blocks (which URDF readers that do not know them skip), the
// gravity in the sidecar.
#include <fmt/format.h>

#include "common/input_error.h"
#include "worker/sim/export/export_formats.h"
#include "worker/sim/export/export_text.h"

namespace molecube::sim {

namespace {

using export_text::Num;
using export_text::Rpy;
using export_text::Vec;

std::string Geometry(const ExportModel& model, const ExportGeometry& g,
                     const std::string& mesh_dir) {
  if (g.mesh < 0) {
    return fmt::format(R"(<box size="{0} {0} {0}"/>)", Num(g.box_edge));
  }
  return fmt::format(R"(<mesh filename="{}/{}.stl"/>)", mesh_dir,
                     model.meshes[static_cast<size_t>(g.mesh)].name);
}

}  // namespace

std::string WriteUrdf(const ExportModel& model, const std::string& mesh_dir) {
  if (model.config.connectors.enabled) {
    throw InputError(
        "cannot export to URDF a creature whose sim config enables connectors: its welds close "
        "loops, and URDF cannot hold a loop (export to MJCF or SDF, which hold the tree and "
        "say the connectors are not in the file)");
  }
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += fmt::format(
      "<!-- {}: a molecube-evo creature (docs/export.md), in its assembled pose: every joint\n"
      "     at angle 0, the lowest face {} m above the ground, before the rest phase. SI units.\n"
      "     One link per rigid group, framed at the joint to its parent with the world's axes;\n"
      "     one continuous joint per molecube, its angle the simulator's (the \"-\" half\n"
      "     turning about the axis relative to the \"+\" half). Gravity {} m/s^2 and the "
      "controller are in the\n"
      "     sidecar JSON; links holding directly joined modules must not collide (the sidecar\n"
      "     lists them). -->\n",
      model.name, fmt::format("{:.4g}", model.clearance_m), Vec(model.gravity));
  out += fmt::format("<robot name=\"{}\">\n", model.name);
  for (const ExportLink& link : model.links) {
    const Eigen::Matrix3d& I = link.inertia;
    out += fmt::format("  <link name=\"{}\">\n", link.name);
    out += fmt::format(
        "    <inertial>\n      <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n      <mass value=\"{}\"/>\n"
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>\n"
        "    </inertial>\n",
        Vec(link.com), Num(link.mass), Num(I(0, 0)), Num(I(0, 1)), Num(I(0, 2)), Num(I(1, 1)),
        Num(I(1, 2)), Num(I(2, 2)));
    for (const ExportGeometry& g : link.geometries) {
      const std::string origin = fmt::format(R"(<origin xyz="{}" rpy="{}"/>)",
                                             Vec(g.pose.translation()), Rpy(g.pose.linear()));
      const std::string geometry = Geometry(model, g, mesh_dir);
      out += fmt::format(
          "    <visual name=\"{0}\">\n      {1}\n      <geometry>{2}</geometry>\n"
          "      <material name=\"{0}\"><color rgba=\"{3}\"/></material>\n    </visual>\n"
          "    <collision name=\"{0}\">\n      {1}\n      <geometry>{2}</geometry>\n"
          "    </collision>\n",
          g.name, origin, geometry, export_text::Rgba(g.rgba));
    }
    out += "  </link>\n";
  }
  for (const ExportJoint& joint : model.joints) {
    out += fmt::format(
        "  <joint name=\"{}\" type=\"continuous\">\n    <parent link=\"{}\"/>\n"
        "    <child link=\"{}\"/>\n    <origin xyz=\"{}\" rpy=\"0 0 0\"/>\n"
        "    <axis xyz=\"{}\"/>\n    <limit effort=\"{}\" velocity=\"{}\"/>\n  </joint>\n",
        joint.name, model.links[static_cast<size_t>(joint.parent_link)].name,
        model.links[static_cast<size_t>(joint.child_link)].name, Vec(joint.origin), Vec(joint.axis),
        Num(model.stall_torque_nm), Num(model.velocity_limit_rad_s));
  }
  // Gazebo reads friction per link; the coefficient is in force, as ours.
  for (const ExportLink& link : model.links) {
    out += fmt::format(
        "  <gazebo reference=\"{}\">\n    <mu1>{}</mu1>\n    <mu2>{}</mu2>\n  </gazebo>\n",
        link.name, Num(model.friction), Num(model.friction));
  }
  out += "</robot>\n";
  return out;
}

}  // namespace molecube::sim
