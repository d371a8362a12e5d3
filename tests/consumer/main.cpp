// Uses an installed Mote: execution spaces and a reduction on every compiled backend, kernel
// normalisation, and a small periodic 1D solver that must keep a uniform state uniform.
// Returns 0 when every check passes.
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <exception>
#include <memory>
#include <vector>

#include "mote/backends/build_config.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/parallel.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/solver.hpp"

int run_extras();  // extras.cpp: the optional libraries (config, io, exact)

namespace {

int failures = 0;

void check(bool ok, const char* what) {
  std::printf("%s: %s\n", ok ? "ok  " : "FAIL", what);
  if (!ok) ++failures;
}

// Integral of W over space for the kernel K in D dimensions with h = 1 (must be 1).
template <class K, int D>
double kernel_integral() {
  using W = mote::KernelND<K, D>;
  const int n = 20000;
  const double rmax = K::radius, dr = rmax / n;
  const double pi = 3.14159265358979323846;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double r = (i + 0.5) * dr;
    const double w = W::w(static_cast<mote::Real>(r), mote::Real(1));
    const double shell = D == 1 ? 2.0 : D == 2 ? 2 * pi * r : 4 * pi * r * r;
    sum += w * shell * dr;
  }
  return sum;
}

}  // namespace

int main() try {
  std::printf("Mote %s consumer\n", MOTE_VERSION_STRING);

  // Execution spaces and a reduction, bit-identical on every backend.
  const std::size_t n = 100000;
  double ref = -1;
  for (mote::Backend b : mote::enabled_backends()) {
    if (b == mote::Backend::Cuda) continue;
    const mote::ExecutionSpace ex = mote::ExecutionSpace::create(b, 2);
    const double s = mote::parallel_reduce<mote::Sum<double>>(
        ex, "consumer::sum", n, [](std::size_t i, double& acc) { acc += 0.5 * double(i); });
    std::printf("      %s: sum = %.1f\n", ex.describe().c_str(), s);
    check(s == 0.25 * double(n) * double(n - 1), "parallel_reduce sum is exact");
    if (ref < 0) ref = s;
    check(s == ref, "parallel_reduce identical across backends");
  }
  check(mote::backend_enabled(mote::Backend::Serial), "Serial backend present");
  check(mote::backend_enabled(mote::Backend::OpenMP) == bool(MOTE_HAVE_OPENMP),
        "build_config.hpp agrees with the library (OpenMP)");

  // Kernels: normalised in 1, 2 and 3 dimensions.
  const double tol = sizeof(mote::Real) == 4 ? 1e-4 : 1e-6;
  check(std::fabs(kernel_integral<mote::M4Kernel, 1>() - 1) < tol, "M4 normalised in 1D");
  check(std::fabs(kernel_integral<mote::M4Kernel, 3>() - 1) < tol, "M4 normalised in 3D");
  check(std::fabs(kernel_integral<mote::WendlandC2Kernel, 2>() - 1) < tol, "WendlandC2 normalised in 2D");
  check(mote::kernel_radius(mote::KernelType::M5) == mote::Real(2.5), "M5 radius");

  // A tiny solver: uniform periodic 1D gas at rest, rho = 1, stays at rest with rho = 1.
  mote::SolverConfig cfg;
  cfg.hydro.dim = 1;
  cfg.box_lo = {0.0};
  cfg.box_hi = {1.0};
  cfg.periodic = {true};
  const mote::ExecutionSpace ex = mote::ExecutionSpace::serial();
  std::unique_ptr<mote::Solver> solver = mote::make_solver(cfg, ex);
  check(solver->dim() == 1, "make_solver made a 1D solver");
  const std::size_t np = 64;
  const double dx = 1.0 / np;
  mote::ParticleSet& ps = solver->particles();
  ps.resize(np);
  const mote::HydroFields& f = solver->fields();
  for (std::size_t i = 0; i < np; ++i) {
    ps.id[i] = static_cast<std::int64_t>(i + 1);
    ps.data(f.x)[i] = static_cast<mote::Real>((i + 0.5) * dx);
    ps.data(f.v)[i] = 0;
    ps.data(f.m)[i] = static_cast<mote::Real>(dx);
    ps.data(f.h)[i] = static_cast<mote::Real>(cfg.hydro.hfact * dx);
    if (f.u.valid()) ps.data(f.u)[i] = 1;
  }
  solver->initialise();
  check(solver->dt() > 0 && std::isfinite(solver->dt()), "initial time step positive");
  const mote::Diagnostics d0 = solver->diagnostics();
  for (int s = 0; s < 10; ++s) solver->step();
  solver->check_finite();
  const mote::Diagnostics d1 = solver->diagnostics();
  double rho_err = 0, rho_spread = 0, vmax = 0;
  const double rho0 = ps.data(f.rho)[0];
  for (std::size_t i = 0; i < np; ++i) {
    rho_err = std::fmax(rho_err, std::fabs(double(ps.data(f.rho)[i]) - 1));
    rho_spread = std::fmax(rho_spread, std::fabs(double(ps.data(f.rho)[i]) - rho0));
    vmax = std::fmax(vmax, std::fabs(double(ps.data(f.v)[i])));
  }
  std::printf("      solver: t = %g after %lld steps, max|rho-1| = %.3g, spread %.3g, max|v| = %.3g\n",
              solver->time(), solver->nsteps(), rho_err, rho_spread, vmax);
  check(solver->nsteps() == 10 && solver->time() > 0, "solver advanced 10 steps");
  // SPH density of a uniform lattice: 1 up to the kernel's discretisation error (~1e-3 for M4).
  check(rho_err < 1e-2, "density close to 1");
  check(rho_spread < 1e-6, "density uniform");
  check(vmax < 1e-6, "gas stays at rest");
  check(std::fabs(d1.mass - 1) < 1e-12 && std::fabs(d1.etot - d0.etot) <= 1e-9 * std::fabs(d0.etot),
        "mass and energy conserved");

  failures += run_extras();
  std::printf(failures == 0 ? "consumer: all checks passed\n" : "consumer: %d check(s) failed\n",
              failures);
  return failures == 0 ? 0 : 1;
} catch (const std::exception& e) {
  std::printf("FAIL: exception: %s\n", e.what());
  return 1;
}
