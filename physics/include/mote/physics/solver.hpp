// The hydrodynamics solver: particles, the neighbour list, and one global leapfrog (kick-drift-kick)
// step with Courant and force limits (PHYSICS.md 1.3). The integrator is a thin sequence of module
// launches: rebuild list if needed -> density/h -> velocity derivatives -> viscosity switch -> EOS ->
// hydro force -> external forces. Solver is the dimension-free interface; HydroSolver<D> implements
// it for D = 1, 2, 3 with the kernel chosen at run time and fixed at compile time inside each launch.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mote/core/box.hpp"
#include "mote/core/execution_space.hpp"
#include "mote/core/fields.hpp"
#include "mote/core/neighbours.hpp"
#include "mote/physics/dust/params.hpp"
#include "mote/physics/external.hpp"
#include "mote/physics/hydro/params.hpp"
#include "mote/physics/mhd/params.hpp"

namespace mote {

// Thrown when a field becomes NaN or infinite; names the particle, field and time.
struct NonFiniteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Thrown by initialise() when the scene is outside the chosen dust method's validity in a way that
// would fail mid-run; names the violated condition and the method to use instead.
struct DustValidityError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Diagnostics {
  double time = 0, dt = 0;
  // ekin: kinetic energy of both phases (the full one fluid's includes m eps (1 - eps) Delta v^2 / 2);
  // etherm: sum m (1 - eps) u, the gas's; etot = ekin + etherm + epot + emag. With an adiabatic gas,
  // no accretion and no cleaning (epsi is not in it), every method conserves etot to the time
  // integration's error (tests/test_dust.cpp, AdiabaticBoxConservesEnergy); the terminal-velocity
  // approximation leaves out the Delta v part of ekin, which is second order in t_s.
  double ekin = 0, etherm = 0, epot = 0, etot = 0;
  double mom[3] = {0, 0, 0};
  double totmom = 0;      // |sum m v|
  double mom_scale = 0;   // sum m |v| (scale for relative momentum conservation)
  double angmom = 0;
  double rhomax = 0, rhomean = 0;
  double alphamax = 0;
  double mass = 0;
  double dust_mass = 0;   // sum m eps (one-fluid dust) or sum of dust-particle masses (two-fluid)
  double ekin_gas = 0, ekin_dust = 0;  // kinetic energy of each phase (two-fluid and one fluid)
  double eps_min = 0, eps_max = 0;
  // MHD: magnetic energy sum m B^2/(2 rho) (in etot), cleaning energy sum m (psi/c_h)^2/(2 rho),
  // and h |div B| / |B| (mean and max over particles with B != 0)
  double emag = 0, epsi = 0, divb_mean = 0, divb_max = 0;
};

// Where a dust method is used outside its validity, counted over the run (PHYSICS.md section 4:
// the terminal-velocity approximation needs t_s below the time step and should not be limited by
// its own diffusion step).
struct DustValidity {
  double max_ts_over_dt = 0;       // max_a t_s,a / dt
  long long steps_ts_above_dt = 0; // steps where some t_s exceeded dt
  long long steps_diffusion_limited = 0;
  long long particles_ts_above_dt = 0;  // at the last such step
  double time_first_violation = -1;
};

// Field handles of the hydro module (Phantom names where they are written).
struct StreamCrossing {
  double mass_fraction = 0;  // share of the dust mass where -div xi >= 1
  double max_fold = 0;       // largest -div xi
};

struct HydroFields {
  FieldRef x, v, a, h, m, rho, omega, u, dudt, alpha, divv, curlv, P, cs, vsig, vpred, upred, rlist,
      xbuild;
  // the radius up to which the cached list of a particle is complete now: rlist at the build, less
  // the bound on the displacements since (the list check); the density iteration keeps R h below it
  FieldRef rvalid;
  // one-fluid dust: the evolved variable (eps or s = sqrt(eps rho)), its rate and predictor,
  // and the derived dust fraction and stopping time
  FieldRef dustevol, ddustevol, dustpred, eps, tstop;
  // full one fluid: the differential velocity Delta v = v_d - v_g, its non-stiff rate, predictor
  FieldRef deltav, ddeltav, deltavpred;
  // MHD: the field (3 components in every dimension), psi/c_h, their rates and predictors; the
  // out-of-plane velocity (3 - D components, 2.5D/1.5D) and its rate and predictor; div B, curl B,
  // the resistivity switch and the fast magnetosonic speed
  FieldRef B, dB, Bpred, psi, dpsi, psipred, vout, aout, voutpred, divB, curlB, alphaB, cfast;
  FieldRef etaO, etaH, etaA;  // non-ideal MHD coefficients per particle
};

class Solver {
 public:
  virtual ~Solver() = default;
  virtual int dim() const = 0;
  // The particle set. Writes through the non-const form take effect from the next step on every
  // backend (on the device the host's copy is uploaded again before it, and the list check
  // decides, as on the CPU, whether the list stays); after adding or removing particles call
  // force_rebuild(). The const form is for reading: on
  // the device it brings the fields back without marking them written (std::as_const(solver) from
  // a non-const solver: a snapshot, a log).
  virtual ParticleSet& particles() = 0;
  virtual const ParticleSet& particles() const = 0;
  virtual const HydroFields& fields() const = 0;
  virtual const HydroParams& params() const = 0;
  virtual const DustParams& dust() const = 0;
  virtual const ExternalForces& external() const = 0;
  virtual const MhdParams& mhd() const = 0;
  const DustValidity& dust_validity() const { return validity_; }
  virtual const ExecutionSpace& exec() const = 0;
  virtual std::vector<double> box_lo() const = 0;
  virtual std::vector<double> box_hi() const = 0;
  virtual std::vector<bool> box_periodic() const = 0;

  // Computes the derivatives and the first time step at the current state (call once after set-up).
  virtual void initialise() = 0;
  // Advances the state by dt() (or by at most dt_max when given).
  virtual void step(double dt_max = 0) = 0;
  // The next neighbour search starts afresh (after a snapshot, so a restart continues identically).
  virtual void force_rebuild() = 0;
  virtual Diagnostics diagnostics() const = 0;
  // Throws NonFiniteError when any particle field holds a NaN or infinity.
  virtual void check_finite() const = 0;
  // Full one fluid: where the ballistic dust displacement xi relative to the gas over about
  // min(t_s, t_run) folds (-div xi >= 1: dust streams cross within t_run; hydro_solver.cpp).
  virtual StreamCrossing stream_crossing(double t_run) = 0;

  double time() const { return time_; }
  double dt() const { return dt_next_; }
  long long nsteps() const { return nsteps_; }
  long long nrebuilds() const { return nrebuilds_; }
  void set_time(double t) { time_ = t; }
  void set_dt(double dt) { dt_next_ = dt; }
  void set_nsteps(long long n) { nsteps_ = n; }
  std::size_t neighbour_pairs() const { return npairs_; }
  // Particles removed inside external.accretion_radius of the point mass, and their mass.
  long long naccreted() const { return naccreted_; }
  double accreted_mass() const { return accreted_mass_; }
  // Derivative evaluations (one per step, plus the one of initialise()) and super-time-stepping
  // substeps of the parabolic non-ideal MHD terms (two neighbour passes each).
  long long nderivs() const { return nderivs_; }
  long long sts_substeps() const { return sts_substeps_; }

 protected:
  double time_ = 0, dt_next_ = 0;
  long long nsteps_ = 0, nrebuilds_ = 0;
  std::size_t npairs_ = 0;
  long long naccreted_ = 0;
  double accreted_mass_ = 0;
  long long nderivs_ = 0, sts_substeps_ = 0;
  DustValidity validity_;
};

struct SolverConfig {
  HydroParams hydro;
  DustParams dust;
  ExternalForces external;
  MhdParams mhd;
  std::vector<double> box_lo, box_hi;
  std::vector<bool> periodic;
  bool fixed_particles = false;  // particles held fixed (diffusion tests)
};

// Creates the solver for config.hydro.dim with an empty particle set; the caller fills positions,
// velocities, masses, h and u via particles()/fields() and then calls initialise().
std::unique_ptr<Solver> make_solver(const SolverConfig& config, const ExecutionSpace& ex);

}  // namespace mote
