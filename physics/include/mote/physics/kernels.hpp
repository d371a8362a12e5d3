// SPH smoothing kernels W(r,h) = sigma_d h^-d f(q), q = r/h, with compact support q < radius:
// the B-spline family M4, M5, M6 (Schoenberg 1946; Price 2012, JCP 231, 759, sec. 2) and the
// Wendland C2, C4, C6 functions in their 3D form (Wendland 1995; Dehnen & Aly 2012), used in every
// dimension with the normalisations of PHYSICS.md table 1.1. Each f is written branch-free with
// max(x, 0), so one template serves scalars (host and device) and SIMD vectors (CPU pair loops).
#pragma once
#include <stdexcept>
#include <string>

#include "mote/backends/build_config.hpp"
#include "mote/core/types.hpp"
#if MOTE_HAVE_SIMD && !defined(__CUDACC__) && !defined(__HIPCC__)
#include "mote/core/simd.hpp"
#endif

namespace mote {

namespace detail {
MOTE_INLINE constexpr Real pi() { return Real(3.14159265358979323846); }
MOTE_INLINE Real pos0(Real x) { return x > Real(0) ? x : Real(0); }
template <class T>
MOTE_INLINE T pow2(const T& a) { return a * a; }
template <class T>
MOTE_INLINE T pow3(const T& a) { return a * a * a; }
template <class T>
MOTE_INLINE T pow4(const T& a) { return pow2(pow2(a)); }
template <class T>
MOTE_INLINE T pow5(const T& a) { return pow4(a) * a; }
}  // namespace detail

// Each kernel: support radius (in h), f(q), f'(q) and sigma for d = 1, 2, 3.
struct M4Kernel {
  static constexpr const char* name = "M4";
  static constexpr Real radius = 2;
  // f = (2-q)^3/4 - (1-q)^3, each bracket only while positive
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    using detail::pos0;
    using detail::pow3;
    return Real(0.25) * pow3(pos0(Real(2) - q)) - pow3(pos0(Real(1) - q));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    using detail::pos0;
    using detail::pow2;
    return Real(-0.75) * pow2(pos0(Real(2) - q)) + Real(3) * pow2(pos0(Real(1) - q));
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(2) / 3 : (d == 2 ? Real(10) / (7 * detail::pi()) : Real(1) / detail::pi());
  }
};

struct M5Kernel {
  static constexpr const char* name = "M5";
  static constexpr Real radius = Real(2.5);
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    using detail::pos0;
    using detail::pow4;
    return pow4(pos0(Real(2.5) - q)) - Real(5) * pow4(pos0(Real(1.5) - q)) +
           Real(10) * pow4(pos0(Real(0.5) - q));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    using detail::pos0;
    using detail::pow3;
    return Real(-4) * pow3(pos0(Real(2.5) - q)) + Real(20) * pow3(pos0(Real(1.5) - q)) -
           Real(40) * pow3(pos0(Real(0.5) - q));
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(1) / 24
                  : (d == 2 ? Real(96) / (1199 * detail::pi()) : Real(1) / (20 * detail::pi()));
  }
};

struct M6Kernel {
  static constexpr const char* name = "M6";
  static constexpr Real radius = 3;
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    using detail::pos0;
    using detail::pow5;
    return pow5(pos0(Real(3) - q)) - Real(6) * pow5(pos0(Real(2) - q)) + Real(15) * pow5(pos0(Real(1) - q));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    using detail::pos0;
    using detail::pow4;
    return Real(-5) * pow4(pos0(Real(3) - q)) + Real(30) * pow4(pos0(Real(2) - q)) -
           Real(75) * pow4(pos0(Real(1) - q));
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(1) / 120
                  : (d == 2 ? Real(7) / (478 * detail::pi()) : Real(1) / (120 * detail::pi()));
  }
};

struct WendlandC2Kernel {
  static constexpr const char* name = "WendlandC2";
  static constexpr Real radius = 2;
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    const T t = detail::pos0(Real(1) - Real(0.5) * q);
    return detail::pow4(t) * (Real(2) * q + Real(1));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    const T t = detail::pos0(Real(1) - Real(0.5) * q);
    return Real(-5) * q * detail::pow3(t);
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(3) / 4
                  : (d == 2 ? Real(7) / (4 * detail::pi()) : Real(21) / (16 * detail::pi()));
  }
};

struct WendlandC4Kernel {
  static constexpr const char* name = "WendlandC4";
  static constexpr Real radius = 2;
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    const T t2 = detail::pow2(detail::pos0(Real(1) - Real(0.5) * q));
    return t2 * t2 * t2 * (Real(35) / Real(12) * q * q + Real(3) * q + Real(1));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    const T t = detail::pos0(Real(1) - Real(0.5) * q);
    return Real(-14) / Real(3) * q * (Real(1) + Real(2.5) * q) * detail::pow5(t);
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(27) / 32
                  : (d == 2 ? Real(9) / (4 * detail::pi()) : Real(495) / (256 * detail::pi()));
  }
};

struct WendlandC6Kernel {
  static constexpr const char* name = "WendlandC6";
  static constexpr Real radius = 2;
  template <class T>
  MOTE_INLINE static T f(const T& q) {
    const T t = detail::pos0(Real(1) - Real(0.5) * q);
    return detail::pow4(detail::pow2(t)) * (Real(4) * q * q * q + Real(6.25) * q * q + Real(4) * q + Real(1));
  }
  template <class T>
  MOTE_INLINE static T df(const T& q) {
    const T t = detail::pos0(Real(1) - Real(0.5) * q);
    const T t7 = detail::pow4(t) * detail::pow3(t);
    return Real(-2.75) * q * (Real(8) * q * q + Real(7) * q + Real(2)) * t7;
  }
  MOTE_INLINE static constexpr Real sigma(int d) {
    return d == 1 ? Real(15) / 16
                  : (d == 2 ? Real(39) / (14 * detail::pi()) : Real(1365) / (512 * detail::pi()));
  }
};

// W, dW/dr and dW/dh in D dimensions for kernel K, given r (scalar or SIMD) and 1/h.
template <class K, int D>
struct KernelND {
  static constexpr Real norm = K::sigma(D);
  static constexpr Real radius = K::radius;
  MOTE_INLINE static Real hinv_d(Real hinv) {
    if constexpr (D == 1) return hinv;
    else if constexpr (D == 2) return hinv * hinv;
    else return hinv * hinv * hinv;
  }
  MOTE_INLINE static Real w(Real r, Real hinv) { return wv(r, hinv); }
  // F = dW/dr (<= 0)
  MOTE_INLINE static Real grad(Real r, Real hinv) { return gradv(r, hinv); }
  // dW/dh = -sigma h^-(d+1) [d f(q) + q f'(q)]
  MOTE_INLINE static Real dwdh(Real r, Real hinv) { return dwdhv(r, hinv); }

  // The same for a SIMD vector of separations (or any type with Real arithmetic).
  template <class T>
  MOTE_INLINE static T wv(const T& r, Real hinv) { return (norm * hinv_d(hinv)) * K::f(T(r * hinv)); }
  template <class T>
  MOTE_INLINE static T gradv(const T& r, Real hinv) {
    return (norm * hinv_d(hinv) * hinv) * K::df(T(r * hinv));
  }
  // F for a vector of separations with a smoothing length per lane (the neighbour's h).
  template <class T>
  MOTE_INLINE static T gradvh(const T& r, const T& hinv) {
    T hd = hinv * hinv;
    if constexpr (D >= 2) hd *= hinv;
    if constexpr (D == 3) hd *= hinv;
    return norm * hd * K::df(T(r * hinv));
  }
  template <class T>
  MOTE_INLINE static T dwdhv(const T& r, Real hinv) {
    const T q = r * hinv;
    return (-norm * hinv_d(hinv) * hinv) * (Real(D) * K::f(q) + q * K::df(q));
  }
};

enum class KernelType { M4, M5, M6, WendlandC2, WendlandC4, WendlandC6 };

inline const char* kernel_name(KernelType k) {
  switch (k) {
    case KernelType::M4: return "M4";
    case KernelType::M5: return "M5";
    case KernelType::M6: return "M6";
    case KernelType::WendlandC2: return "WendlandC2";
    case KernelType::WendlandC4: return "WendlandC4";
    case KernelType::WendlandC6: return "WendlandC6";
  }
  return "?";
}

inline KernelType parse_kernel(const std::string& s) {
  for (KernelType k : {KernelType::M4, KernelType::M5, KernelType::M6, KernelType::WendlandC2,
                       KernelType::WendlandC4, KernelType::WendlandC6})
    if (s == kernel_name(k)) return k;
  throw std::invalid_argument("unknown kernel '" + s +
                              "' (choose M4, M5, M6, WendlandC2, WendlandC4, WendlandC6)");
}

// Calls f(K{}) with the kernel type chosen at run time: the choice becomes a compile-time type.
template <class F>
decltype(auto) visit_kernel(KernelType k, F&& f) {
  switch (k) {
    case KernelType::M5: return f(M5Kernel{});
    case KernelType::M6: return f(M6Kernel{});
    case KernelType::WendlandC2: return f(WendlandC2Kernel{});
    case KernelType::WendlandC4: return f(WendlandC4Kernel{});
    case KernelType::WendlandC6: return f(WendlandC6Kernel{});
    case KernelType::M4:
    default: return f(M4Kernel{});
  }
}

inline Real kernel_radius(KernelType k) {
  return visit_kernel(k, [](auto kern) { return decltype(kern)::radius; });
}

}  // namespace mote
