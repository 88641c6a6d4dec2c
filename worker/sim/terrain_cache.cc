#include "worker/sim/terrain_cache.h"

#include <algorithm>
#include <bit>
#include <list>

#include "common/mutex.h"

namespace molecube::sim {

namespace {

// Every input RoughTerrain's constructor reads, the doubles by their bits:
// equal keys give bitwise equal heightfields. A setting the constructor
// comes to read must join this key.
struct Key {
  uint64_t seed, roughness, cell, extent, module_size;
  friend bool operator==(const Key&, const Key&) = default;
};

Key KeyOf(const TerrainSpec& spec, double module_size_m) {
  return {spec.seed, std::bit_cast<uint64_t>(spec.roughness_modules),
          std::bit_cast<uint64_t>(spec.cell_modules), std::bit_cast<uint64_t>(spec.extent_modules),
          std::bit_cast<uint64_t>(module_size_m)};
}

struct Entry {
  Key key;
  std::shared_ptr<const RoughTerrain> terrain;
};

// The process's cache, most recently used first. Caching keeps the worker
// stateless in what matters: a heightfield is a pure function of its key,
// so a hit gives exactly what a build would.
struct Cache {
  Mutex mutex;
  std::list<Entry> entries MOLECUBE_GUARDED_BY(mutex);
  int64_t builds MOLECUBE_GUARDED_BY(mutex) = 0;
};

Cache& TheCache() {
  static Cache cache;
  return cache;
}

}  // namespace

std::shared_ptr<const RoughTerrain> SharedRoughTerrain(const TerrainSpec& spec,
                                                       double module_size_m) {
  const Key key = KeyOf(spec, module_size_m);
  Cache& cache = TheCache();
  // Built under the lock: a build takes 0.1 ms at the defaults (80 ms at
  // the largest grid, 1001 x 1001) and happens once per settings, and two
  // threads that need the same new terrain then build it once.
  MutexLock lock(cache.mutex);
  const auto hit = std::find_if(cache.entries.begin(), cache.entries.end(), [&](const Entry& e) {
    return e.key == key;
  });
  if (hit != cache.entries.end()) {
    cache.entries.splice(cache.entries.begin(), cache.entries, hit);
    return hit->terrain;
  }
  cache.entries.push_front({key, std::make_shared<const RoughTerrain>(spec, module_size_m)});
  ++cache.builds;
  if (static_cast<int>(cache.entries.size()) > kRoughTerrainCacheSize)
    cache.entries.pop_back();  // an evaluation still using it keeps its own reference
  return cache.entries.front().terrain;
}

int64_t RoughTerrainBuilds() {
  Cache& cache = TheCache();
  MutexLock lock(cache.mutex);
  return cache.builds;
}

}  // namespace molecube::sim
