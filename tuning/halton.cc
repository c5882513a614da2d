#include "avoidlab/tuning/halton.h"

namespace avoidlab {
namespace {

int NthPrime(int n) {  // n = 0 -> 2
  int count = -1;
  for (int p = 2;; ++p) {
    bool prime = true;
    for (int q = 2; q * q <= p; ++q) {
      if (p % q == 0) {
        prime = false;
        break;
      }
    }
    if (prime && ++count == n) return p;
  }
}

double RadicalInverse(long long i, int base) {
  double result = 0.0;
  double f = 1.0 / base;
  for (; i > 0; i /= base, f /= base)
    result += f * static_cast<double>(i % base);
  return result;
}

}  // namespace

std::vector<double> HaltonPoint(long long index, int dimensions) {
  std::vector<double> x(static_cast<std::size_t>(dimensions));
  for (int d = 0; d < dimensions; ++d) {
    x[static_cast<std::size_t>(d)] = RadicalInverse(index, NthPrime(d));
  }
  return x;
}

}  // namespace avoidlab
