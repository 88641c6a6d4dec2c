// SDF 1.9: a world with the creature's gravity, a ground plane with its
// friction, and the creature as a model of one link per rigid group and a
// revolute joint per molecube.
#include <fmt/format.h>

#include "worker/sim/export/export_formats.h"
#include "worker/sim/export/export_text.h"

namespace molecube::sim {

namespace {

using export_text::Num;
using export_text::Rpy;
using export_text::Vec;

// The friction both of Gazebo's engines read: ODE's mu and mu2, and
// Bullet's; the coefficient is in force, as the simulator's.
std::string Surface(double mu, const std::string& pad) {
  return fmt::format(
      "{0}<surface>\n{0}  <friction>\n{0}    <ode><mu>{1}</mu><mu2>{1}</mu2></ode>\n"
      "{0}    <bullet><friction>{1}</friction><friction2>{1}</friction2></bullet>\n"
      "{0}  </friction>\n{0}</surface>\n",
      pad, Num(mu));
}

}  // namespace

std::string WriteSdf(const ExportModel& model, const std::string& mesh_dir) {
  const SimConfig& config = model.config;
  std::string out;
  out += "<?xml version=\"1.0\"?>\n";
  out += fmt::format(
      "<!-- A molecube-evo creature (docs/export.md) in its assembled pose: every joint at angle\n"
      "     0, the lowest face {} m above the ground, before the rest phase. SI units. One link\n"
      "     per rigid group, framed at the joint to its parent with the world's axes; one\n"
      "     revolute joint per molecube, unlimited, its angle the simulator's (the \"-\" half\n"
      "     turning about the axis relative to the \"+\" half). The controller, its genes and its "
      "rate ({} Hz) are in\n"
      "     the sidecar JSON, as are the pairs of links that must not collide. -->\n",
      fmt::format("{:.4g}", model.clearance_m), Num(config.control.rate_hz));
  out += "<sdf version=\"1.9\">\n  <world name=\"molecube\">\n";
  out += fmt::format("    <gravity>{}</gravity>\n", Vec(model.gravity));
  out += fmt::format(
      "    <physics name=\"molecube\" type=\"ode\">\n      <max_step_size>{}</max_step_size>\n"
      "      <real_time_factor>1</real_time_factor>\n    </physics>\n",
      Num(config.PhysicsStepS()));
  out +=
      "    <model name=\"molecube_ground\">\n      <static>true</static>\n      <link "
      "name=\"plane\">\n"
      "        <collision name=\"plane\">\n          <geometry><plane><normal>0 0 1</normal>"
      "<size>100 100</size></plane></geometry>\n";
  out += Surface(model.friction, "          ");
  out +=
      "        </collision>\n        <visual name=\"plane\">\n          <geometry><plane>"
      "<normal>0 0 1</normal><size>100 100</size></plane></geometry>\n        </visual>\n"
      "      </link>\n    </model>\n";
  out += fmt::format("    <model name=\"{}\">\n", model.name);
  out += fmt::format("      <self_collide>{}</self_collide>\n",
                     config.self_collision ? "true" : "false");
  for (const ExportLink& link : model.links) {
    const Eigen::Matrix3d& I = link.inertia;
    out += fmt::format("      <link name=\"{}\">\n        <pose>{} 0 0 0</pose>\n", link.name,
                       Vec(link.origin));
    out += fmt::format(
        "        <inertial>\n          <pose>{} 0 0 0</pose>\n          <mass>{}</mass>\n"
        "          <inertia><ixx>{}</ixx><ixy>{}</ixy><ixz>{}</ixz><iyy>{}</iyy><iyz>{}</iyz>"
        "<izz>{}</izz></inertia>\n        </inertial>\n",
        Vec(link.com), Num(link.mass), Num(I(0, 0)), Num(I(0, 1)), Num(I(0, 2)), Num(I(1, 1)),
        Num(I(1, 2)), Num(I(2, 2)));
    for (const ExportGeometry& g : link.geometries) {
      const std::string pose =
          fmt::format("<pose>{} {}</pose>", Vec(g.pose.translation()), Rpy(g.pose.linear()));
      const std::string geometry =
          g.mesh < 0 ? fmt::format("<box><size>{0} {0} {0}</size></box>", Num(g.box_edge))
                     : fmt::format("<mesh><uri>{}/{}.stl</uri></mesh>", mesh_dir,
                                   model.meshes[static_cast<size_t>(g.mesh)].name);
      const auto& c = g.rgba;
      out += fmt::format(
          "        <collision name=\"{0}\">\n          {1}\n          <geometry>{2}</geometry>\n",
          g.name, pose, geometry);
      out += Surface(model.friction, "          ");
      out += fmt::format(
          "        </collision>\n        <visual name=\"{0}\">\n          {1}\n"
          "          <geometry>{2}</geometry>\n          <material><ambient>{3}</ambient>"
          "<diffuse>{3}</diffuse></material>\n        </visual>\n",
          g.name, pose, geometry, fmt::format("{:.4g} {:.4g} {:.4g} 1", c[0], c[1], c[2]));
    }
    out += "      </link>\n";
  }
  for (const ExportJoint& joint : model.joints) {
    out += fmt::format(
        "      <joint name=\"{}\" type=\"revolute\">\n        <parent>{}</parent>\n"
        "        <child>{}</child>\n        <axis>\n          <xyz>{}</xyz>\n"
        "          <limit><lower>-1e16</lower><upper>1e16</upper><effort>{}</effort>"
        "<velocity>{}</velocity></limit>\n        </axis>\n      </joint>\n",
        joint.name, model.links[static_cast<size_t>(joint.parent_link)].name,
        model.links[static_cast<size_t>(joint.child_link)].name, Vec(joint.axis),
        Num(model.stall_torque_nm), Num(model.velocity_limit_rad_s));
  }
  out += "    </model>\n  </world>\n</sdf>\n";
  return out;
}

}  // namespace molecube::sim
