// Configure-time probe of std::experimental::simd (cmake/MoteSimdProbe.cmake): the masked
// operations the pair loops use (where(mask, v) = / -= / +=, max, sqrt, reduce) on the widest
// native vector, against the same arithmetic done one lane at a time. Exits 0 when they agree.
// Clang 14 with libstdc++ 12 under -march=native on an AVX-512 CPU fails it: every masked
// assignment there leaves its operand unchanged (so a pair loop's out-of-range lanes keep their
// masses, or its in-range ones lose them), and the hydro forces came out zero.
#include <experimental/simd>

#include <algorithm>
#include <cmath>

namespace stdx = std::experimental;

int main() {
  using V = stdx::native_simd<double>;
  alignas(64) double a[V::size()], b[V::size()], want[V::size()];
  for (std::size_t i = 0; i < V::size(); ++i) {
    a[i] = double(i + 1);
    b[i] = double(V::size() - i);
  }
  const double c = 0.5 * double(V::size()) + 0.5;
  V x(a, stdx::vector_aligned), y(b, stdx::vector_aligned);
  stdx::where(x > c, x) -= y;
  stdx::where(x < -c, x) += y;
  stdx::where(!(x < c), y) = 0.0;
  V r = stdx::sqrt(x * x + y);
  stdx::where(r > 1.0, r) = stdx::max(r, y);
  double sum = 0;
  for (std::size_t i = 0; i < V::size(); ++i) {
    double xi = a[i], yi = b[i];
    if (xi > c) xi -= yi;
    if (xi < -c) xi += yi;
    if (!(xi < c)) yi = 0.0;
    double ri = std::sqrt(xi * xi + yi);
    if (ri > 1.0) ri = std::max(ri, yi);
    want[i] = ri;
    sum += ri;
  }
  alignas(64) double got[V::size()];
  r.copy_to(got, stdx::vector_aligned);
  for (std::size_t i = 0; i < V::size(); ++i)
    if (std::fabs(got[i] - want[i]) > 1e-12 * std::fabs(want[i])) return 1;
  return std::fabs(stdx::reduce(r) - sum) <= 1e-12 * sum ? 0 : 2;
}
