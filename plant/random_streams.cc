#include "avoidlab/plant/random_streams.h"

#include <cmath>
#include <numbers>

namespace avoidlab {
namespace {

// SplitMix64 finaliser: a bijective 64-bit mixer with full avalanche.
constexpr std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

constexpr std::uint64_t kGolden = 0x9e3779b97f4a7c15ULL;

}  // namespace

std::uint64_t RandomStreams::Bits(Stream stream, std::uint64_t object,
                                  std::uint64_t step,
                                  std::uint64_t index) const {
  // Each key component is absorbed by one full mixing round, so keys that
  // differ in any component give unrelated outputs.
  std::uint64_t h = Mix(seed_ + kGolden);
  h = Mix(h ^ (run_ + 1 * kGolden));
  h = Mix(h ^ (static_cast<std::uint64_t>(stream) + 2 * kGolden));
  h = Mix(h ^ (object + 3 * kGolden));
  h = Mix(h ^ (step + 4 * kGolden));
  h = Mix(h ^ (index + 5 * kGolden));
  return h;
}

double RandomStreams::Uniform(Stream stream, std::uint64_t object,
                              std::uint64_t step, std::uint64_t index) const {
  // 53 random mantissa bits, offset by half an ulp: never 0, never 1.
  const std::uint64_t bits = Bits(stream, object, step, index) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
}

double RandomStreams::Normal(Stream stream, std::uint64_t object,
                             std::uint64_t step, std::uint64_t index) const {
  const double u1 = Uniform(stream, object, step, 2 * index);
  const double u2 = Uniform(stream, object, step, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace avoidlab
