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

// The key without its index: each component absorbed by one full mixing
// round, so keys that differ in any component give unrelated outputs.
std::uint64_t Prefix(std::uint64_t seed, std::uint64_t run, Stream stream,
                     std::uint64_t object, std::uint64_t step) {
  std::uint64_t h = Mix(seed + kGolden);
  h = Mix(h ^ (run + 1 * kGolden));
  h = Mix(h ^ (static_cast<std::uint64_t>(stream) + 2 * kGolden));
  h = Mix(h ^ (object + 3 * kGolden));
  return Mix(h ^ (step + 4 * kGolden));
}

// 53 random mantissa bits, offset by half an ulp: never 0, never 1.
double UniformOf(std::uint64_t prefix, std::uint64_t index) {
  const std::uint64_t bits = Mix(prefix ^ (index + 5 * kGolden)) >> 11;
  return (static_cast<double>(bits) + 0.5) * 0x1.0p-53;
}

// Box-Muller over the uniforms 2 index and 2 index + 1.
double NormalOf(std::uint64_t prefix, std::uint64_t index) {
  const double u1 = UniformOf(prefix, 2 * index);
  const double u2 = UniformOf(prefix, 2 * index + 1);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

}  // namespace

double StepDraws::Uniform(std::uint64_t index) const {
  return UniformOf(prefix_, index);
}

void StepDraws::Uniforms(std::uint64_t first, std::size_t count,
                         double* out) const {
  for (std::size_t k = 0; k < count; ++k)
    out[k] = UniformOf(prefix_, first + k);
}

double StepDraws::Normal(std::uint64_t index) const {
  return NormalOf(prefix_, index);
}

Eigen::Vector2d StepDraws::NormalPair(std::uint64_t index) const {
  const double u1 = UniformOf(prefix_, 2 * index);
  const double u2 = UniformOf(prefix_, 2 * index + 1);
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(a), r * std::sin(a)};
}

StepDraws RandomStreams::Step(Stream stream, std::uint64_t object,
                              std::uint64_t step) const {
  return StepDraws(Prefix(seed_, run_, stream, object, step));
}

double RandomStreams::Uniform(Stream stream, std::uint64_t object,
                              std::uint64_t step, std::uint64_t index) const {
  return UniformOf(Prefix(seed_, run_, stream, object, step), index);
}

double RandomStreams::Normal(Stream stream, std::uint64_t object,
                             std::uint64_t step, std::uint64_t index) const {
  return NormalOf(Prefix(seed_, run_, stream, object, step), index);
}

}  // namespace avoidlab
