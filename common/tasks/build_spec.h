// BUILD's settings: the C++ mirror of molecube.v1.BuildSpec, whose comments
// give each field's unit and range (the defaults here equal the schema's),
// and the scene and stages they make. The task itself is
// worker/sim/tasks/build_task.h; docs/reconfiguration.md, "Building".
#pragma once

#include <cstdint>
#include <vector>

#include "common/stage_spec.h"

namespace molecube {

// A block's pose or a slot's in BUILD's frame (module units): the origin
// on the ground at the creature's front as it settled, x right, y ahead.
struct BlockPose {
  double x_modules = 0.0;
  double y_modules = 0.0;
  double z_modules = 0.0;  // the bottom face's height
  double yaw_deg = 0.0;    // about z, counter-clockwise seen from above
  friend bool operator==(const BlockPose&, const BlockPose&) = default;
};

enum class StructureLayout { kRow = 0, kStack = 1 };

struct BuildSpec {
  static constexpr const char* kKind = "BUILD";
  double block_size_modules = 1.0;
  double block_mass_kg = 0.2;
  double block_friction = 0.8;
  // Given poses (both listed, or neither: the generator's).
  std::vector<BlockPose> blocks;
  std::vector<BlockPose> slots;
  // The generator.
  int count = 1;
  double distance_modules = 1.0;
  double spacing_modules = 2.0;
  double side_modules = 2.0;
  StructureLayout layout = StructureLayout::kRow;
  double scatter_modules = 0.0;
  uint64_t seed = 1;
  double place_tolerance_modules = 0.25;
  double place_tolerance_deg = 15.0;
  // None: BuildStages' default.
  std::vector<StageSpec> stages;
  friend bool operator==(const BuildSpec&, const BuildSpec&) = default;
};

// BUILD's stage kinds, each about the current block (docs/reconfiguration.md).
inline constexpr const char* kReachBlock = "REACH_BLOCK";
inline constexpr const char* kLatchBlock = "LATCH_BLOCK";
inline constexpr const char* kBringBlock = "BRING_BLOCK";
inline constexpr const char* kReleaseBlock = "RELEASE_BLOCK";

struct BuildScene {
  std::vector<BlockPose> blocks;
  std::vector<BlockPose> slots;
};

// The scene of the settings: the listed poses, or the generator's, drawn
// from its seed alone (the same in every trial).
BuildScene MakeBuildScene(const BuildSpec& spec);

// The stages BUILD scores: the listed ones, or for each slot in turn
// REACH_BLOCK (ends 0.1 modules from the block: the connectors' default
// capture distance), LATCH_BLOCK, BRING_BLOCK (ends within the placing
// tolerance) and RELEASE_BLOCK, each of weight 1.
std::vector<StageSpec> BuildStages(const BuildSpec& spec);

}  // namespace molecube
