#include "worker/sim/replay/replay_json.h"

#include <algorithm>
#include <cmath>

#include "common/trials.h"
#include "worker/sim/replay/scene.h"
#include "worker/sim/replay/upright_frame.h"

namespace molecube::replay {

namespace {

// Coordinates as integers of their unit: small JSON, read back by scaling.
constexpr double kPositionUnit = 1e-5;    // m, the parts' corners
constexpr double kPoseUnit = 1e-4;        // m, the groups' positions and the centre of mass
constexpr double kQuaternionUnit = 1e-5;  // the groups' orientations

int64_t InUnits(double value, double unit) {
  return std::llround(value / unit);
}

nlohmann::json PartsJson(const Recording& recording) {
  nlohmann::json parts = nlohmann::json::array();
  for (const PartMesh& mesh : BuildMeshes(recording.layout, recording.config.module_size_m)) {
    std::vector<int64_t> positions;
    positions.reserve(mesh.triangles.size() * 9);
    for (const Triangle& t : mesh.triangles) {
      for (const Eigen::Vector3d& corner : t.corners) {
        for (int axis = 0; axis < 3; ++axis)
          positions.push_back(InUnits(corner[axis], kPositionUnit));
      }
    }
    parts.push_back({{"group", mesh.group},
                     {"colour", {mesh.colour[0], mesh.colour[1], mesh.colour[2]}},
                     {"positions", positions}});
  }
  return parts;
}

nlohmann::json PoseJson(const Eigen::Isometry3d& pose) {
  const Eigen::Quaterniond q(pose.rotation());
  const Eigen::Vector3d& p = pose.translation();
  return {InUnits(p.x(), kPoseUnit),       InUnits(p.y(), kPoseUnit),
          InUnits(p.z(), kPoseUnit),       InUnits(q.x(), kQuaternionUnit),
          InUnits(q.y(), kQuaternionUnit), InUnits(q.z(), kQuaternionUnit),
          InUnits(q.w(), kQuaternionUnit)};
}

// The task's scene (docs/tasks.md): its name, its boxes' edge lengths, its
// marker, its goal slots (each a pose and edge lengths) and its terrain (heights on a grid of a
// quarter module, 32 x 32 modules about the start), all in pose units.
nlohmann::json SceneJson(const Recording& recording) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const Eigen::Vector3d& size : recording.box_sizes) {
    boxes.push_back(
        {InUnits(size.x(), kPoseUnit), InUnits(size.y(), kPoseUnit), InUnits(size.z(), kPoseUnit)});
  }
  nlohmann::json scene = {{"task", recording.config.task.kind()}, {"box_sizes", boxes}};
  if (recording.marker) {
    const Eigen::Vector3d& m = *recording.marker;
    scene["marker"] = {InUnits(m.x(), kPoseUnit), InUnits(m.y(), kPoseUnit),
                       InUnits(m.z(), kPoseUnit)};
  }
  if (!recording.slots.empty()) {
    nlohmann::json slots = nlohmann::json::array();
    for (const sim::GoalSlot& slot : recording.slots) {
      slots.push_back({{"pose", PoseJson(slot.pose)},
                       {"size",
                        {InUnits(slot.size.x(), kPoseUnit), InUnits(slot.size.y(), kPoseUnit),
                         InUnits(slot.size.z(), kPoseUnit)}}});
    }
    scene["slots"] = slots;
  }
  const TerrainSamples terrain = SampleTerrain(recording, 4, 16);
  if (terrain.side > 0) {
    std::vector<int64_t> heights;
    heights.reserve(terrain.heights.size());
    for (double h : terrain.heights)
      heights.push_back(InUnits(h, kPoseUnit));
    scene["terrain"] = {{"x0", InUnits(terrain.x0, kPoseUnit)},
                        {"y0", InUnits(terrain.y0, kPoseUnit)},
                        {"step", InUnits(terrain.step, kPoseUnit)},
                        {"side", terrain.side},
                        {"heights", heights}};
  }
  return scene;
}

// The turn that draws the scene upright (worker/sim/replay/upright_frame.h), as
// molecube-view draws it: full doubles, as it is one transform, not a frame's.
nlohmann::json UprightJson(const Recording& recording) {
  const Eigen::Isometry3d upright = UprightFromWorld(recording);
  const Eigen::Quaterniond q(upright.rotation());
  const Eigen::Vector3d& p = upright.translation();
  const SimConfig trial_config =
      TrialConfig(recording.config, DrawTrial(recording.config, recording.trial));
  return {{"quaternion", {q.x(), q.y(), q.z(), q.w()}},
          {"translation_m", {p.x(), p.y(), p.z()}},
          {"ground_tilt_deg", trial_config.ground_tilt_deg},
          {"ground_tilt_azimuth_deg", trial_config.ground_tilt_azimuth_deg}};
}

// Every face that is ever welded in the recording, once: its body (a
// group, or a box) and its square's corners in that body's frame, in
// position units (scene.h's FaceSquare); and the index of each face.
struct ConnectorFaces {
  nlohmann::json squares = nlohmann::json::array();
  std::vector<std::pair<WeldFace, int>> index;
  int Of(const Recording& recording, const WeldFace& face) {
    for (const auto& [known, i] : index) {
      if (known.module == face.module && known.face == face.face && known.block == face.block)
        return i;
    }
    const FaceSquare square = ConnectorSquare(recording.layout, recording.box_sizes, face,
                                              recording.config.module_size_m);
    std::vector<int64_t> corners;
    for (const Eigen::Vector3d& corner : square.corners) {
      // Just outside the face, so that the part's own face does not hide it.
      const Eigen::Vector3d p = corner + 0.01 * recording.config.module_size_m * square.normal;
      for (int axis = 0; axis < 3; ++axis)
        corners.push_back(InUnits(p[axis], kPositionUnit));
    }
    nlohmann::json entry = {{"corners", corners}};
    entry[square.group >= 0 ? "group" : "box"] = square.group >= 0 ? square.group : square.box;
    squares.push_back(entry);
    index.emplace_back(face, static_cast<int>(index.size()));
    return index.back().second;
  }
};

}  // namespace

nlohmann::json ReplayJson(const Recording& recording, int frames_per_second) {
  const double dt = recording.config.time_step_s;
  const int every =
      std::max(1, static_cast<int>(std::lround(1.0 / (std::max(1, frames_per_second) * dt))));
  nlohmann::json frames = nlohmann::json::array();
  const int count = static_cast<int>(recording.frames.size());
  const bool connectors = recording.config.connectors.enabled;
  ConnectorFaces faces;
  for (int f = every - 1; f < count; f += every) {
    const Frame& frame = recording.frames[static_cast<size_t>(f)];
    nlohmann::json poses = nlohmann::json::array();
    for (const Eigen::Isometry3d& pose : frame.group_poses)
      poses.push_back(PoseJson(pose));
    nlohmann::json boxes = nlohmann::json::array();
    for (const Eigen::Isometry3d& pose : frame.box_poses)
      boxes.push_back(PoseJson(pose));
    frames.push_back({{"t", recording.Seconds(f)},
                      {"boxes", boxes},
                      {"fitness_so_far", recording.FitnessSoFar(f)},
                      {"com",
                       {InUnits(frame.com.x(), kPoseUnit), InUnits(frame.com.y(), kPoseUnit),
                        InUnits(frame.com.z(), kPoseUnit)}},
                      {"poses", poses}});
    if (connectors) {
      std::vector<int> welded;
      for (const WeldFace& face : frame.welded_faces)
        welded.push_back(faces.Of(recording, face));
      frames.back()["welded"] = welded;
    }
    if (!frame.stage.empty())
      frames.back()["stage"] = frame.stage;
    if (!recording.slots.empty())
      frames.back()["placed"] = frame.placed_boxes;
  }
  nlohmann::json replay = {{"format", kReplayFormat},
                           {"position_unit_m", kPositionUnit},
                           {"pose_unit_m", kPoseUnit},
                           {"quaternion_unit", kQuaternionUnit},
                           {"time_step_s", dt},
                           {"frame_every_steps", every},
                           {"rest_seconds", recording.config.RestSteps() * dt},
                           {"module_size_m", recording.config.module_size_m},
                           {"groups", recording.layout.group_count},
                           {"trial", recording.trial},
                           {"fitness", recording.result.fitness},
                           {"status", StatusName(recording.result.status)},
                           {"parts", PartsJson(recording)},
                           {"scene", SceneJson(recording)},
                           {"upright_from_world", UprightJson(recording)},
                           {"frames", frames}};
  // With connectors: the trial's captures, releases and breaks, their
  // times in seconds of the motion phase (docs/reconfiguration.md).
  // Each frame's welded faces index connector_faces.
  if (connectors) {
    replay["welds"] = WeldsJson(recording.result.welds);
    replay["connector_faces"] = faces.squares;
    replay["motion_seconds"] = recording.config.motion_s;
  }
  return replay;
}

}  // namespace molecube::replay
