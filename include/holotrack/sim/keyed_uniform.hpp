#pragma once
// Counter-based uniform draws on [0, 1): SplitMix64 over the words of a key, 53 bits. A draw depends on its key
// alone, so a run's random parameters are the same wherever and in whatever order it is run (docs/study.md).
#include <cstdint>
#include <initializer_list>

namespace holotrack::sim {

// One SplitMix64 output step (Steele, Lea, Flood, "Fast splittable pseudorandom number generators", 2014).
constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// h = splitmix64(w_0), then h = splitmix64(h ^ w_i) for each further word; the top 53 bits of h over 2^53.
constexpr double keyed_uniform(std::initializer_list<std::uint64_t> words) noexcept {
  std::uint64_t h = 0;
  bool first = true;
  for (const std::uint64_t w : words) {
    h = first ? splitmix64(w) : splitmix64(h ^ w);
    first = false;
  }
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}

}  // namespace holotrack::sim
