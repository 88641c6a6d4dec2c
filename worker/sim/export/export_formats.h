// The creature of an ExportModel (export_model.h) in the formats other
// simulators read (docs/export.md): URDF (ROS, PyBullet, Isaac), MJCF
// (MuJoCo) and SDF (Gazebo), with its part meshes as binary STL and what
// the formats cannot hold (the controller and its genes, the control rate,
// the motor's servo loop) in a sidecar JSON.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/representations/mujoco_spec.h"
#include "worker/sim/export/export_model.h"

namespace molecube::sim {

enum class ExportFormat { kUrdf, kMjcf, kSdf };

// "urdf", "mjcf", "sdf"; nullopt for anything else.
std::optional<ExportFormat> ParseExportFormat(const std::string& name);

// What an MJCF states beyond the creature: MuJoCo's settings (the
// config's own when its representation is MUJOCO, else MujocoSpec's
// defaults), and whether it has actuators (the MUJOCO world drives the
// joints itself).
struct MjcfOptions {
  MujocoSpec settings;
  bool actuators = true;
};
// The options an export of this config writes.
MjcfOptions ExportMjcfOptions(const SimConfig& config);

// The file's text; mesh_dir: where its meshes are, relative to the file.
std::string WriteUrdf(const ExportModel& model, const std::string& mesh_dir);
std::string WriteMjcf(const ExportModel& model, const std::string& mesh_dir,
                      const MjcfOptions& options);
std::string WriteSdf(const ExportModel& model, const std::string& mesh_dir);
// A mesh as a binary STL file's bytes.
std::string StlBytes(const ExportMesh& mesh);
// What the formats cannot hold: the genome, the sim config, the controller
// and its rate, the motor model and its servo loop, each joint's module.
// The same for every format, so the exports of one stem share it.
nlohmann::json SidecarJson(const ExportModel& model, const std::string& mesh_dir);

// The files an export writes: FILE, its meshes in STEM_meshes/ beside it,
// and its sidecar STEM.molecube.json.
struct ExportedFiles {
  std::string model, sidecar, mesh_dir;
  std::vector<std::string> meshes;
};
// Writes them, each whole then renamed into place. Throws InputError when
// a file cannot be written, naming it.
ExportedFiles WriteExport(const ExportModel& model, ExportFormat format, const std::string& path);

}  // namespace molecube::sim
