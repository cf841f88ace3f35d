// sim/random.h — reproducible random streams for the synthetic lab.
//
// A scenario has one seed. Every consumer of randomness (subject variation, rig, each take's noise,
// drop-outs, ghosts, ...) draws from its own std::mt19937_64 whose seed is derived from the scenario seed and
// a stream name:
//   sub_seed = SplitMix64(seed XOR Fnv1a64(stream_name)),
// with FNV-1a (64-bit, offset basis 0xcbf29ce484222325, prime 0x100000001b3) over the name's bytes and
// SplitMix64 (Steele, Lea & Flood 2014: add 0x9e3779b97f4a7c15, then the two xor-shift-multiply rounds) as
// the finaliser. Streams are named "<what>" or "<what>/<take>", e.g. "subject", "rig",
// "take/walk_fast/noise". So adding a take or reordering takes changes no other stream, and the same seed
// gives the same bytes on the same standard library (std::normal_distribution is implementation-defined
// across libraries; the engine itself is fully specified).
#pragma once

#include <cstdint>
#include <random>
#include <string_view>

namespace mocap::sim {

std::uint64_t Fnv1a64(std::string_view bytes);
std::uint64_t SplitMix64(std::uint64_t x);
// The seed of a named stream (formula above).
std::uint64_t StreamSeed(std::uint64_t seed, std::string_view stream_name);
// A generator for a named stream.
std::mt19937_64 StreamRng(std::uint64_t seed, std::string_view stream_name);

// Uniform in [lo, hi).
double Uniform(std::mt19937_64& rng, double lo, double hi);
// Normal with mean 0 and standard deviation sigma (sigma = 0 gives exactly 0 without drawing).
double Gaussian(std::mt19937_64& rng, double sigma);

}  // namespace mocap::sim
