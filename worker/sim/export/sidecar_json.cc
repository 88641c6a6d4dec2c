// The sidecar JSON: what URDF, MJCF and SDF cannot hold, so that the
// exported creature can be driven as the simulator drives it.
#include <google/protobuf/text_format.h>

#include "common/build_info.h"
#include "common/genome_file.h"
#include "common/physics_version.h"
#include "common/proto_codec.h"
#include "worker/sim/export/export_formats.h"

namespace molecube::sim {

namespace {

nlohmann::json Vector(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

std::string MotorText(const SimConfig& config) {
  if (config.motor.model != MotorModel::kDcServo) {
    return "VELOCITY_ROW: a velocity constraint row of the solver, its impulse clamped to the "
           "stall torque times the step; only as stiff as the solver's iterations make it";
  }
  return "DC_SERVO: a DC gearmotor, torque = stall_torque_nm * (u - w / no_load_speed_rad_s) "
         "at joint velocity w for voltage fraction u in [-1, 1] (the MJCF's actuator). A "
         "velocity servo drives it: it holds the target velocity while the line allows, solved "
         "implicitly with the joints, else it runs at u = +-1. The target is the controller's "
         "command plus position_gain_per_s times the joint angle's lag behind the integral of "
         "the commands since the motion began, that lag held within +-max_lag_rad (past it the "
         "integral is dragged along with the joint)";
}

}  // namespace

nlohmann::json SidecarJson(const ExportModel& model, const std::string& mesh_dir) {
  const SimConfig& config = model.config;
  std::string config_text;
  google::protobuf::TextFormat::PrintToString(SimConfigToProto(config), &config_text);
  nlohmann::json links = nlohmann::json::array();
  for (const ExportLink& link : model.links) {
    nlohmann::json parts = nlohmann::json::array();
    for (const ExportGeometry& g : link.geometries)
      parts.push_back(g.name);
    links.push_back({{"name", link.name},
                     {"group", link.group},
                     {"origin_m", Vector(link.origin)},
                     {"mass_kg", link.mass},
                     {"parts", parts}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (const ExportJoint& joint : model.joints) {
    joints.push_back({{"name", joint.name},
                      {"module", joint.module},
                      {"parent", model.links[static_cast<size_t>(joint.parent_link)].name},
                      {"child", model.links[static_cast<size_t>(joint.child_link)].name},
                      {"child_holds", joint.child_holds_plus ? "plus" : "minus"},
                      {"axis", Vector(joint.axis)}});
  }
  nlohmann::json excluded = nlohmann::json::array();
  for (const auto& [a, b] : model.excluded_pairs) {
    excluded.push_back(
        {model.links[static_cast<size_t>(a)].name, model.links[static_cast<size_t>(b)].name});
  }
  return {
      {"molecube_export", 1},
      {"model_name", model.name},
      {"mesh_dir", mesh_dir},
      {"generator", std::string("molecube-sim ") + kBuildId},
      {"physics_version", kPhysicsVersion},
      {"pose",
       "assembled: every joint at angle 0, the lowest face clearance_m above the ground, as at "
       "the start of the rest phase (which then lets the creature settle under gravity)"},
      {"clearance_m", model.clearance_m},
      {"units", "SI: m, kg, s, rad, N, N m"},
      {"gravity_m_s2", Vector(model.gravity)},
      {"friction", model.friction},
      {"restitution", model.restitution},
      {"self_collision", config.self_collision},
      {"no_collision_between", excluded},
      {"controller",
       {{"kind", config.controller.kind()},
        {"rate_hz", config.control.rate_hz},
        {"ticks",
         "the controller reads its sensors and sets every motor's target at t = k / rate_hz "
         "from the start of each phase, and the targets hold until the next tick"}}},
      {"genome", GenomeToJson(model.genome)},
      {"motor",
       {{"model", config.motor.model == MotorModel::kDcServo ? "DC_SERVO" : "VELOCITY_ROW"},
        {"stall_torque_nm", model.stall_torque_nm},
        {"no_load_speed_rad_s", config.motor.no_load_speed_rad_s},
        {"position_gain_per_s", config.motor.position_gain_per_s},
        {"max_lag_rad", config.motor.max_lag_rad},
        {"how", MotorText(config)}}},
      {"phases_s", {{"rest", config.rest_s}, {"motion", config.motion_s}}},
      {"time_step_s", config.time_step_s},
      {"physics_step_s", config.PhysicsStepS()},
      {"task", config.task.kind()},
      {"connectors",
       config.connectors.enabled
           ? "enabled in the sim config, but not in the file: the latches' welds form and "
             "break during the motion, which no export format can state"
           : "off"},
      {"links", links},
      {"joints", joints},
      {"sim_config", config_text},
  };
}

}  // namespace molecube::sim
