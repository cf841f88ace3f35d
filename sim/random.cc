#include "sim/random.h"

namespace mocap::sim {

std::uint64_t Fnv1a64(std::string_view bytes) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t StreamSeed(std::uint64_t seed, std::string_view stream_name) {
  return SplitMix64(seed ^ Fnv1a64(stream_name));
}

std::mt19937_64 StreamRng(std::uint64_t seed, std::string_view stream_name) {
  return std::mt19937_64(StreamSeed(seed, stream_name));
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

double Gaussian(std::mt19937_64& rng, double sigma) {
  if (sigma == 0) return 0;
  return std::normal_distribution<double>(0.0, sigma)(rng);
}

}  // namespace mocap::sim
