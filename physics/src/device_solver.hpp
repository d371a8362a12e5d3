// The device solver (device_solver.cpp): make_solver hands it scenes run with backend cuda.
#pragma once
#include <cstddef>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "mote/physics/solver.hpp"

namespace mote {

// The skin of the next neighbour list, shared by the host and device solvers: the configured skin,
// or skin_fast where pairs approach by more than half of it per step (the list is then rebuilt
// every step whatever the skin; hydro_solver.cpp, adapt_skin, says why).
inline constexpr Real skin_fast = Real(0.01);
inline Real next_skin(Real per_step, Real configured) {
  return 2 * per_step > configured ? (skin_fast < configured ? skin_fast : configured) : configured;
}

// Whether a failed absolute list check goes on to the relative one. On a list built at skin_fast
// (the flow outran the configured skin: pairs closing in by more than half of it a step) the
// relative check cannot keep the list, and its passes (reductions, the cells' boxes) cost about
// 5 % of an Orszag-Tang step, so it runs on every skin_probe-th such check only: enough to see
// the flow slow down and give the configured skin back. fast_checks counts those checks; the
// solvers zero it where they reset the skin (force_rebuild, the upload), so every backend and a
// restart probe on the same steps.
inline constexpr long long skin_probe = 8;
inline bool probe_relative(Real skin, Real configured, long long& fast_checks) {
  if (!(skin < configured)) return true;
  return ++fast_checks % skin_probe == 0;
}

// Accretion (external.accretion_radius): the new order of the particles, the survivors in their
// order and then the accreted, whose mass and number are added to mass and count in index order;
// the host and device solvers both take it, so every space removes the same particles with the
// same sums.
template <class Inside>
std::vector<LocalIndex> accretion_order(std::size_t n, Inside inside, const Real* m, double& mass, long long& count) {
  std::vector<LocalIndex> order, gone;
  order.reserve(n);
  for (std::size_t i = 0; i < n; ++i) (inside(i) ? gone : order).push_back(static_cast<LocalIndex>(i));
  for (LocalIndex i : gone) mass += m[i];
  count += static_cast<long long>(gone.size());
  order.insert(order.end(), gone.begin(), gone.end());
  return order;
}

// An accretion that would remove every particle stops the run (nothing would be left to step:
// the time step of no particles is infinite), naming the key, the count and when.
[[noreturn]] inline void throw_every_particle_accreted(const ExternalForces& ext, std::size_t n, double time,
                                                       long long step) {
  std::ostringstream os;
  os.precision(10);
  os << "external.accretion_radius = " << ext.accretion_radius << ": every particle left (" << n
     << ") is inside it after step " << step << " (t = " << time
     << "); nothing would be left to evolve (a smaller radius, or an earlier run.tmax)";
  throw std::runtime_error(os.str());
}

// The full one fluid's dust fraction must stay within [0, 1]: outside it the stopping time
// eps (1 - eps) rho / K changes sign (and 1 - eps, the gas fraction, divides the Delta v rate), so
// Delta v runs away within a few steps and the time step collapses. eps leaves it where the dust
// goes nonlinear, in clumps that empty the gas or in streams that cross, which one velocity per
// particle cannot follow. Both solvers stop at the first evaluation that sees it, naming the
// particle of the smallest id there (so every backend names the same one), its eps and position.
[[noreturn]] inline void throw_dust_fraction_outside(const ParticleSet& ps, const HydroFields& f, int dim, double time,
                                                     long long step) {
  const Real* eps = ps.data(f.eps);
  std::size_t k = ps.size();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if ((eps[i] < 0 || eps[i] > 1) && (k == ps.size() || ps.id[i] < ps.id[k])) k = i;
  if (k == ps.size()) throw std::logic_error("throw_dust_fraction_outside: every eps is within [0, 1]");
  std::ostringstream os;
  os.precision(6);
  os << "dust fraction eps = " << eps[k] << " outside [0, 1] at particle " << ps.id[k] << " (x =";
  for (int d = 0; d < dim; ++d) os << (d ? ", " : " ") << ps.data(f.x, d)[k];
  os << ") in step " << step + 1 << " from t = " << time
     << ": the full one fluid carries the dust on the mixture's particles, one velocity each, which cannot follow "
        "the dust where it goes nonlinear (clumps that empty the gas, streams that cross); "
        "use dust.method = two_fluid";
  throw NonFiniteError(os.str());
}

// The device step of any scene the host solver runs; throws std::runtime_error where no device is
// usable.
std::unique_ptr<Solver> make_device_solver(const SolverConfig& config, const ExecutionSpace& ex);

}  // namespace mote
