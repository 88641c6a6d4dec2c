#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "common/input_error.h"
#include "worker/sim/export/export_formats.h"

namespace molecube::sim {

namespace {

// Whole, then renamed: a reader never sees half a file.
void WriteWhole(const std::filesystem::path& path, const std::string& bytes) {
  const std::filesystem::path partial = path.string() + ".partial";
  std::ofstream out(partial, std::ios::binary | std::ios::trunc);
  out << bytes;
  out.close();  // flushed before the check: a full disk shows here
  std::error_code error;
  if (out.fail()) {
    std::filesystem::remove(partial, error);
    throw InputError(fmt::format("cannot write {}", partial.string()));
  }
  std::filesystem::rename(partial, path, error);
  if (error) {
    const std::string why = error.message();
    std::filesystem::remove(partial, error);
    throw InputError(fmt::format("cannot write {}: {}", path.string(), why));
  }
}

}  // namespace

std::optional<ExportFormat> ParseExportFormat(const std::string& name) {
  if (name == "urdf")
    return ExportFormat::kUrdf;
  if (name == "mjcf")
    return ExportFormat::kMjcf;
  if (name == "sdf")
    return ExportFormat::kSdf;
  return std::nullopt;
}

ExportedFiles WriteExport(const ExportModel& model, ExportFormat format, const std::string& path) {
  const std::filesystem::path file(path);
  const std::filesystem::path dir = file.parent_path();
  const std::string stem = file.stem().string();
  if (stem.empty())
    throw InputError(fmt::format("-o {}: the file needs a name", path));
  const std::string mesh_dir = stem + "_meshes";
  // The text first: a refusal (URDF with connectors) writes nothing.
  std::string text;
  switch (format) {
    case ExportFormat::kUrdf:
      text = WriteUrdf(model, mesh_dir);
      break;
    case ExportFormat::kMjcf:
      text = WriteMjcf(model, mesh_dir, ExportMjcfOptions(model.config));
      break;
    case ExportFormat::kSdf:
      text = WriteSdf(model, mesh_dir);
      break;
  }
  ExportedFiles files;
  files.model = file.string();
  files.mesh_dir = (dir / mesh_dir).string();
  files.sidecar = (dir / (stem + ".molecube.json")).string();
  std::error_code error;
  // A creature of passive cubes alone has boxes only, and no mesh directory.
  const std::filesystem::path made = model.meshes.empty() ? dir : dir / mesh_dir;
  if (!made.empty())
    std::filesystem::create_directories(made, error);
  if (error)
    throw InputError(fmt::format("cannot create {}: {}", made.string(), error.message()));
  for (const ExportMesh& mesh : model.meshes) {
    files.meshes.push_back((dir / mesh_dir / (mesh.name + ".stl")).string());
    WriteWhole(files.meshes.back(), StlBytes(mesh));
  }
  WriteWhole(files.sidecar, SidecarJson(model, mesh_dir).dump(2) + "\n");
  WriteWhole(file, text);
  return files;
}

}  // namespace molecube::sim
