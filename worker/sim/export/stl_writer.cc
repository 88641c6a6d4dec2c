// Binary STL: an 80-byte header, the triangle count, then per triangle its
// normal and corners as little-endian floats and a zero attribute word.
#include <bit>
#include <cstdint>
#include <cstring>

#include "worker/sim/export/export_formats.h"

namespace molecube::sim {

namespace {

static_assert(std::endian::native == std::endian::little, "STL is little-endian");

void Put(std::string* out, const void* data, size_t size) {
  out->append(static_cast<const char*>(data), size);
}

void PutVector(std::string* out, const Eigen::Vector3d& v) {
  const float xyz[3] = {static_cast<float>(v.x()), static_cast<float>(v.y()),
                        static_cast<float>(v.z())};
  Put(out, xyz, sizeof xyz);
}

}  // namespace

std::string StlBytes(const ExportMesh& mesh) {
  std::string out(80, '\0');
  const std::string header = "molecube-evo part mesh " + mesh.name;
  std::memcpy(out.data(), header.data(), std::min<size_t>(header.size(), 80));
  const auto count = static_cast<uint32_t>(mesh.triangles.size());
  Put(&out, &count, sizeof count);
  for (const auto& t : mesh.triangles) {
    PutVector(&out, (t[1] - t[0]).cross(t[2] - t[0]).normalized());
    for (const Eigen::Vector3d& corner : t)
      PutVector(&out, corner);
    const uint16_t attribute = 0;
    Put(&out, &attribute, sizeof attribute);
  }
  return out;
}

}  // namespace molecube::sim
