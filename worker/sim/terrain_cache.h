// The ROUGH terrain's heightfields, built once per process for each set of
// settings that determines one (its seed, roughness, cell, extent and the
// module size) and shared, read-only, by every evaluation that needs it:
// the default grid is 81 x 81 = 6,561 draws, which every evaluation of a
// TERRAIN run would otherwise redo. Thread-safe: the worker's evaluation
// threads call it at once; a heightfield is immutable once built.
#pragma once

#include <cstdint>
#include <memory>

#include "common/tasks/terrain_spec.h"
#include "worker/sim/terrain.h"

namespace molecube::sim {

// The heightfield of `spec` at `module_size_m`: the one cached for these
// settings, else built now (and cached, dropping the least recently used
// beyond kRoughTerrainCacheSize). Equal, bit for bit, to
// RoughTerrain(spec, module_size_m).
std::shared_ptr<const RoughTerrain> SharedRoughTerrain(const TerrainSpec& spec,
                                                       double module_size_m);

// Heightfields kept at most: a run uses one; a worker that serves runs of
// several terrains in turn keeps the last few. The largest grid allowed
// (1001 x 1001 nodes) is 8 MB.
inline constexpr int kRoughTerrainCacheSize = 4;

// How many heightfields this process has built through SharedRoughTerrain
// (for the tests).
int64_t RoughTerrainBuilds();

}  // namespace molecube::sim
