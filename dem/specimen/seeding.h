#pragma once
// Seeds for GSL generators derived from the scene seed, so that each random quantity has its own stream
// and depends only on the seed and what it belongs to (never on thread count, storage order or the clock).
#include <gsl/gsl_rng.h>

#include <cstdint>
#include <memory>

namespace rockdem {

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijection on 64-bit words with full avalanche.
constexpr std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// Streams of one scene: particle sizes, positions of the random packing, bond strengths.
enum class StreamTag : std::uint64_t { Sizes = 1, Positions = 2, Bonds = 3 };

// Seed of the stream `tag` of a scene: mix64(mix64(seed) ^ tag).
constexpr std::uint64_t derive_seed(std::uint64_t scene_seed, StreamTag tag) {
  return mix64(mix64(scene_seed) ^ static_cast<std::uint64_t>(tag));
}

// Seed of the stream of the bond {a, b} (unordered): the pair (min, max) packed into one 64-bit key is
// injective, and mix64 is a bijection, so distinct bonds of one scene get distinct 64-bit seeds.
// GSL's generators keep only 32 bits of a seed (taus2 and mt19937 seed from s mod 2^32), so two of N bonds share a
// stream with probability about N^2 / 2^33 (0.1 for 30 000 bonds): such a pair gets equal strengths,
// which is harmless for the statistics.
constexpr std::uint64_t bond_stream_seed(std::uint64_t scene_seed, std::uint32_t a, std::uint32_t b) {
  const std::uint64_t lo = a < b ? a : b;
  const std::uint64_t hi = a < b ? b : a;
  return mix64(derive_seed(scene_seed, StreamTag::Bonds) ^ ((hi << 32) | lo));
}

// An owned GSL generator (Mersenne Twister MT19937).
struct GslRngDeleter {
  void operator()(gsl_rng* r) const { gsl_rng_free(r); }
};
using GslRng = std::unique_ptr<gsl_rng, GslRngDeleter>;

inline GslRng make_rng(std::uint64_t seed) {
  GslRng r(gsl_rng_alloc(gsl_rng_mt19937));
  gsl_rng_set(r.get(), static_cast<unsigned long>(seed));
  return r;
}

}  // namespace rockdem
