// Internal to the experiments module: a value built once per key and then shared read-only by
// every run of a sweep (worlds, sites, trained models).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace rfidslam::experiments {

/// The value `make()` returns for `key`, built on the first call and kept for the process.
/// Thread-safe; each call site (each `Make` type) has its own cache. The lock is held while
/// building, so concurrent runs wait for the first one rather than building twice.
template <typename Key, typename Make>
const auto& build_once(const Key& key, Make&& make) {
  using Value = decltype(make());
  static std::mutex mutex;
  static std::map<Key, std::unique_ptr<const Value>> cache;
  const std::lock_guard lock(mutex);
  std::unique_ptr<const Value>& slot = cache[key];
  if (!slot) slot = std::make_unique<const Value>(std::forward<Make>(make)());
  return *slot;
}

}  // namespace rfidslam::experiments
