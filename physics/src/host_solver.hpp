// HydroSolver<D>: fields, neighbour-list upkeep and the kick-drift-kick step (see solver.hpp).
// Private to physics/src: each dimension is compiled in its own translation unit
// (host_solver_<D>d.cpp, which instantiates make_host_solver<D>), so that a parallel build
// compiles the three in parallel; hydro_solver.cpp holds make_solver.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "mote/core/parallel.hpp"
#include "mote/physics/dust/drag.hpp"
#include "mote/physics/dust/two_fluid.hpp"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/eos.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/mhd/force.hpp"
#include "mote/physics/mhd/sts.hpp"
#include "mote/physics/solver.hpp"
#include "mote/physics/step_loops.hpp"
#include "device_solver.hpp"
#include "diagnostics.hpp"
#include "host_solver_decl.hpp"

namespace mote {

namespace host_detail {

template <int D>
class HydroSolver final : public Solver {
 public:
  HydroSolver(const SolverConfig& cfg, const ExecutionSpace& ex)
      : p_(cfg.hydro), dust_(cfg.dust), ext_(cfg.external), mhd_(cfg.mhd), ex_(ex), fixed_(cfg.fixed_particles) {
    skin_ = p_.skin;
    for (int d = 0; d < D; ++d) {
      box_.lo[d] = static_cast<Real>(cfg.box_lo.at(d));
      box_.hi[d] = static_cast<Real>(cfg.box_hi.at(d));
      box_.periodic[d] = cfg.periodic.at(d);
    }
    // Output fields first, in Phantom's order.
    f_.x = ps_.add_field({"xyz", D, true, true});
    f_.v = ps_.add_field({"vxyz", D, true, true});
    f_.h = ps_.add_field({"h", 1, true, true});
    if (p_.evolve_u()) f_.u = ps_.add_field({"u", 1, true, true});
    f_.rho = ps_.add_field({"rho", 1, true, false});
    f_.a = ps_.add_field({"fxyz", D, false, true});
    if (p_.evolve_u()) f_.dudt = ps_.add_field({"dudt", 1, false, true});
    if (p_.visc_switch != ViscositySwitch::None) f_.alpha = ps_.add_field({"alpha", 1, true, true});
    f_.divv = ps_.add_field({"divv", 1, true, true});
    if (p_.visc_switch == ViscositySwitch::CullenDehnen && D > 1)
      f_.curlv = ps_.add_field({"curlv", 1, false, false});
    f_.m = ps_.add_field({"mass", 1, false, false});
    f_.omega = ps_.add_field({"omega", 1, false, false});
    f_.P = ps_.add_field({"pressure", 1, false, false});
    f_.cs = ps_.add_field({"cs", 1, false, false});
    f_.vsig = ps_.add_field({"vsigmax", 1, false, false});
    f_.vpred = ps_.add_field({"vpred", D, false, false});
    if (p_.evolve_u()) f_.upred = ps_.add_field({"upred", 1, false, false});
    f_.rlist = ps_.add_field({"rlist", 1, false, false});
    f_.rvalid = ps_.add_field({"rvalid", 1, false, false});
    f_.xbuild = ps_.add_field({"xbuild", D, false, false});
    if (dust_.one_fluid()) {
      // Phantom's names: dustfrac (eps) and tstop are written; the evolved variable is
      // eps itself or s = sqrt(eps rho) (dust.variable)
      f_.eps = ps_.add_field({"dustfrac", 1, true, false});
      // the Delta v kick decays on t_s: a restart needs the t_s of the last evaluation
      f_.tstop = ps_.add_field({"tstop", 1, true, dust_.full_one_fluid()});
      f_.dustevol = ps_.add_field({"dustevol", 1, false, true});
      if (dust_.evolves_eps()) f_.ddustevol = ps_.add_field({"ddustevol", 1, false, true});
      f_.dustpred = ps_.add_field({"dustpred", 1, false, false});
      if (dust_.full_one_fluid()) {
        f_.deltav = ps_.add_field({"deltavxyz", D, true, true});
        f_.ddeltav = ps_.add_field({"ddeltav", D, false, true});
        f_.deltavpred = ps_.add_field({"deltavpred", D, false, false});
      }
    }
    if (mhd_.enabled) {
      // Phantom's names where it has them (Bxyz, psi, divB, curlBxyz); psi holds psi/c_h
      f_.B = ps_.add_field({"Bxyz", 3, true, true});
      f_.psi = ps_.add_field({"psi", 1, true, true});
      f_.divB = ps_.add_field({"divB", 1, true, false});
      f_.curlB = ps_.add_field({"curlBxyz", 3, true, false});
      f_.alphaB = ps_.add_field({"alphaB", 1, true, true});
      if (D < 3) {
        f_.vout = ps_.add_field({"vperp", 3 - D, true, true});
        f_.aout = ps_.add_field({"fperp", 3 - D, false, true});
        f_.voutpred = ps_.add_field({"vperppred", 3 - D, false, false});
      }
      f_.dB = ps_.add_field({"dBevol", 3, false, true});
      f_.dpsi = ps_.add_field({"dpsi", 1, false, true});
      f_.Bpred = ps_.add_field({"Bpred", 3, false, false});
      f_.psipred = ps_.add_field({"psipred", 1, false, false});
      f_.cfast = ps_.add_field({"cfast", 1, false, false});
      if (mhd_.nonideal()) {
        f_.etaO = ps_.add_field({"eta_OR", 1, true, false});
        f_.etaH = ps_.add_field({"eta_HE", 1, true, false});
        f_.etaA = ps_.add_field({"eta_AD", 1, true, false});
      }
    }
    if (dust_.two_fluid()) {
      f_.tstop = ps_.add_field({"tstop", 1, true, false});  // smallest pair stopping time
      if (dust_.implicit_drag) drag_rate_ = ps_.add_field({"dragrate", 1, false, false});
      // explicit drag with an energy equation: the drag heating's change along a kick (two_fluid.hpp)
      else if (p_.evolve_u() && !fixed_ && dust_.exact_drag_heating)
        drag_slope_ = ps_.add_field({"dragheat_slope", 1, false, true,
                                     "with dust.drag_heating = exact (the snapshot was written with dust.drag_heating "
                                     "= rate, or by a Mote before the exact heating): restart it with "
                                     "dust.drag_heating = rate"});
      sigma_drag_ = visit_kernel(p_.kernel, [](auto kern) { return Real(double_hump_norm<decltype(kern)>(D)); });
    }
  }

  int dim() const override { return D; }
  ParticleSet& particles() override { return ps_; }
  const ParticleSet& particles() const override { return ps_; }
  const HydroFields& fields() const override { return f_; }
  const HydroParams& params() const override { return p_; }
  const DustParams& dust() const override { return dust_; }
  const ExternalForces& external() const override { return ext_; }
  const MhdParams& mhd() const override { return mhd_; }
  const ExecutionSpace& exec() const override { return ex_; }
  std::vector<double> box_lo() const override { return std::vector<double>(box_.lo, box_.lo + D); }
  std::vector<double> box_hi() const override { return std::vector<double>(box_.hi, box_.hi + D); }
  std::vector<bool> box_periodic() const override { return std::vector<bool>(box_.periodic, box_.periodic + D); }
  // After a snapshot (and after a restart from one) the next neighbour search starts afresh. The
  // implicit two-fluid drag acts in the first kick, before any search, on densities, sound speeds
  // and the list: those are rebuilt here from the snapshot's state, the same way in both runs.
  void force_rebuild() override {
    rebuild_next_ = true;
    skin_ = p_.skin;
    fast_checks_ = 0;
    ngas_ = 0;  // until the rebuild orders the phases again
    if (drag_rate_.valid()) {
      copy_predictor(0);
      rebuild();
      density();
      eos();
    }
  }

  void initialise() override {
    const std::size_t n = ps_.size();
    if (n == 0) throw std::runtime_error("solver has no particles");
    // A set-up may place particles outside a periodic box (a displaced lattice, a periodic image):
    // the neighbour grid and the minimum image assume [lo, hi), so they are mapped back first.
    for (int d = 0; d < D; ++d) {
      if (!box_.periodic[d]) continue;
      Real* xd = ps_.data(f_.x, d);
      const Box<D> box = box_;
      parallel_for(ex_, "step::wrap", n, [=](std::size_t i) { xd[i] = box.wrap_x(d, xd[i]); });
    }
    if (f_.alpha.valid()) {
      Real* al = ps_.data(f_.alpha);
      for (std::size_t i = 0; i < n; ++i) al[i] = p_.alpha;
    }
    if (dust_.one_fluid()) {
      // set-ups give the dust fraction; the evolved variable may be s = sqrt(eps rho), which
      // needs the density first
      rebuild();
      density();
      Real* ev = ps_.data(f_.dustevol);
      const Real* eps = ps_.data(f_.eps);
      const Real* rho = ps_.data(f_.rho);
      const bool sq = dust_.diffuses() && dust_.sqrt_rho_eps;
      parallel_for(ex_, "dust::state", n, [=](std::size_t i) { ev[i] = sq ? std::sqrt(eps[i] * rho[i]) : eps[i]; });
      if (f_.ddustevol.valid()) std::fill(ps_.data(f_.ddustevol), ps_.data(f_.ddustevol) + n, Real(0));
      if (f_.ddeltav.valid())
        for (int d = 0; d < D; ++d) std::fill(ps_.data(f_.ddeltav, d), ps_.data(f_.ddeltav, d) + n, Real(0));
      if (f_.tstop.valid()) std::fill(ps_.data(f_.tstop), ps_.data(f_.tstop) + n, Real(1));
    }
    copy_predictor(0);
    rebuild_next_ = true;
    derivs(0);
    if (drag_slope_.valid()) drag_work();  // v* = v here: no kick to close
    dt_next_ = timestep();
    check_dust_validity(dt_next_);
    if (dust_.full_one_fluid()) {
      refuse_one_fluid_through_shocks();
      refuse_one_fluid_stream_crossing();
    }
  }

  // The full one fluid carries the dust on the gas particles, so the dust velocity field must stay
  // single-valued. Dust with inertia (t_s not small against the time it takes to fall through the
  // structure) overshoots: streams from different places cross (in a settling column, dust from
  // the surface at St ~ 10 reaches the midplane in about a quarter orbit and runs into the slower
  // dust below; eps leaves [0, 1] and the run stops). The estimate: the ballistic displacement of the
  // dust relative to the gas, xi = (1 - eps)(Delta v tau + F tau^2 / 2), over
  // tau = t_s t_run / (t_s + t_run) (about min(t_s, t_run), smooth where t_s crosses t_run), with F
  // the non-stiff rate of Delta v; the streams cross where the map x -> x + xi folds, -div xi >= 1.
  // Dust in terminal velocity (t_s << t_run) relaxes without crossing and gives tau ~ t_s, small.
  // F is held constant over tau: right for a balanced force (the settling column's pressure
  // support against gravity), conservative for an unbalanced one, a sound wave's, which reverses
  // within 1/(k c_s). So a seeded dusty-box mode is refused where that force is strong and short:
  // its gas pressure is uniform, but the SPH pressure gradient over the seeded mixture density is
  // not zero, a second-order error (max |d Delta v/dt| 1.5e-2, 5.0e-3, 1.3e-3, 3.4e-4 at 64, 128,
  // 256, 512 particles for mote-dustybox setup.mode=8 setup.amplitude=1e-3) that starts a sound wave;
  // with K = 0.01 and t_run = 10 the estimate folds 50 %, 37.5 %, 15.6 % of the dust mass (max
  // -div xi 11.3, 4.2, 1.16) and passes at 512 (0, max 0.31).
  void refuse_one_fluid_stream_crossing() {
    double t_run = dust_.run_time;
    if (dust_.run_steps >= 0) t_run = std::min(t_run, double(dust_.run_steps) * dt_next_);
    if (!(t_run > 0) || !f_.deltav.valid() || !f_.ddeltav.valid()) return;
    const StreamCrossing c = stream_crossing(t_run);
    // 10 % of the dust mass: the free surface of a column (SPH pressure gradients and divergences
    // are one-sided there) folds on a few particles whatever t_run, a share that falls with
    // resolution (dustysettle, t_run = 1: 6 %, 2 %, 0.2 % at 100, 400, 3200 particles, and those
    // runs are accurate); crossing in the bulk takes 11 to 26 % from t_run = 1.4 to 3, where the
    // runs go wrong and stop at t = 1.7 to 2.2 (the time step collapses, or one particle's h runs away)
    if (c.mass_fraction < 0.1) return;
    std::ostringstream os;
    os.precision(3);
    os << "dust.method = one_fluid: dust streams would cross within the run (t_run = " << t_run
       << "): the ballistic dust displacement relative to the gas over about min(t_s, t_run) folds (-div xi >= 1) on "
       << 100 * c.mass_fraction << " % of the dust mass (max -div xi = " << c.max_fold << ", " << ps_.size()
       << " particles); one dust velocity per particle cannot hold crossing streams (eps would leave [0, 1]). "
          "Use dust.method = two_fluid (dust particles), or a shorter run.tmax";
    throw DustValidityError(os.str());
  }

  StreamCrossing stream_crossing(double t_run) override {
    StreamCrossing c;
    if (!f_.deltav.valid() || !f_.ddeltav.valid()) return c;
    const std::size_t n = ps_.size();
    aligned_vector<Real> xi(D * n), div(n);
    const Real* ts = ps_.data(f_.tstop);
    const Real* eps = ps_.data(f_.eps);
    for (int d = 0; d < D; ++d) {
      const Real* dv = ps_.data(f_.deltav, d);
      const Real* F = ps_.data(f_.ddeltav, d);
      Real* out = xi.data() + d * n;
      parallel_for(ex_, "dust::validity", n, [=](std::size_t i) {
        const double tau = double(ts[i]) * t_run / (double(ts[i]) + t_run);
        out[i] = Real((1 - double(eps[i])) * (dv[i] * tau + 0.5 * F[i] * tau * tau));
      });
    }
    // div xi with the velocity-divergence operator of the density pass, over the cached list
    // where it is current; where a rebuild is due (after an accretion or force_rebuild(), or when
    // a device solver has brought its state, in its own order, back to this one), over the pairs
    // of the current state (R h, no skin), built here: the solver's list, order and counts stay
    NeighbourList<D> fresh;
    if (rebuild_next_) {
      check_finite();
      aligned_vector<Real> rad(n);
      const Real* h = ps_.data(f_.h);
      Real* r = rad.data();
      const Real R = kernel_radius(p_.kernel);
      parallel_for(ex_, "dust::validity", n, [=](std::size_t i) { r[i] = R * h[i]; });
      const Real* x[D];
      for (int d = 0; d < D; ++d) x[d] = ps_.data(f_.x, d);
      fresh.build(ex_, x, r, n, box_);
    }
    visit_kernel(p_.kernel, [&](auto kern) {
      VelocityDerivsFunctor<D, decltype(kern)> fn;
      for (int d = 0; d < D; ++d) {
        fn.x[d] = ps_.data(f_.x, d);
        fn.v[d] = xi.data() + d * n;
      }
      fill_pair_inputs(fn);
      if (rebuild_next_) {
        fn.off = fresh.offsets();
        fn.nbr = fresh.indices();
      }
      fn.divv = div.data();
      fn.curlv = nullptr;
      parallel_for(ex_, "dust::validity", n, fn);
    });
    const Real* dd = div.data();
    const Real* m = ps_.data(f_.m);
    const double md = parallel_reduce<Sum<double>>(ex_, "dust::validity", n,
                                                   [=](std::size_t i, double& s) { s += double(eps[i]) * m[i]; });
    const double mf = parallel_reduce<Sum<double>>(ex_, "dust::validity", n, [=](std::size_t i, double& s) {
      s += -dd[i] >= 1 ? double(eps[i]) * m[i] : 0.0;
    });
    c.max_fold = parallel_reduce<Max<double>>(ex_, "dust::validity", n,
                                              [=](std::size_t i, double& s) { s = std::max(s, -double(dd[i])); });
    c.mass_fraction = md > 0 ? mf / md : 0;
    return c;
  }

  // The full one fluid carries one velocity for the mixture: where a flow converges supersonically
  // (a shock forms) while the dust is not in terminal velocity (t_s above the time step), dust
  // from both sides would have to interpenetrate, and the dust fraction leaves [0, 1] or h
  // collapses within the first steps (tests/test_dust_extremes.cpp: Mach 2 already). Refused
  // before the first step, naming the numbers.
  void refuse_one_fluid_through_shocks() const {
    const std::size_t n = ps_.size();
    const Real* h = ps_.data(f_.h);
    const Real* cs = ps_.data(f_.cs);
    const Real* divv = ps_.data(f_.divv);
    // compression across a smoothing length over the sound speed, -h div v / c_s, on particles
    // whose t_s is above the time step: shear (a disc's differential rotation, with approach
    // speeds between neighbours above c_s where h > H) does not count, a collision does
    // (Mach-50 colliding flows: about 15); 2 leaves room for the noise of a disordered set-up
    const Real* ts = ps_.data(f_.tstop);
    const Real dt = Real(dt_next_);
    const Real mach = parallel_reduce<Max<Real>>(ex_, "dust::validity", n, [=](std::size_t a, Real& mx) {
      const Real m = ts[a] > dt ? -h[a] * divv[a] / cs[a] : Real(0);
      mx = m > mx ? m : mx;
    });
    if (mach <= 2) return;
    const std::size_t slow = parallel_reduce<Sum<std::size_t>>(ex_, "dust::validity", n, [=](std::size_t a, std::size_t& c) {
      c += ts[a] > dt && -h[a] * divv[a] > 2 * cs[a] ? 1 : 0;
    });
    std::ostringstream os;
    os << "dust.method = one_fluid: the flow converges at Mach " << mach
       << " (-h div v / c_s > 2: a shock forms at t = 0) where t_s exceeds the time step " << dt << ", on " << slow
       << " of " << n << " particles; one velocity for the mixture cannot carry dust through such a shock (eps would leave [0, 1]). "
          "Use dust.method = two_fluid (dust particles), or tva where t_s is below the time step";
    throw DustValidityError(os.str());
  }

  void step(double dt_max) override {
    double dt = dt_next_;
    if (dt_max > 0 && dt > dt_max) dt = dt_max;
    const Real hdt = Real(0.5 * dt);
    const std::size_t n = ps_.size();
    kick(hdt, false);
    if (!fixed_) {
      // drift, with the smoothing length predicted from dh/dt = h div v / d
      loops::Drift<D> dr;
      for (int d = 0; d < D; ++d) {
        dr.x[d] = ps_.data(f_.x, d);
        dr.v[d] = ps_.data(f_.v, d);
      }
      dr.h = ps_.data(f_.h);
      dr.divv = ps_.data(f_.divv);
      dr.box = box_;
      dr.dt = Real(dt);
      parallel_for(ex_, "step::drift", n, dr);
    }
    copy_predictor(hdt);
    derivs(dt);
    kick(hdt, true);
    if (mhd_.enabled && mhd_.sts && mhd_.parabolic()) super_time_step(dt);  // operator split
    time_ += dt;
    ++nsteps_;
    accrete();
    dt_next_ = timestep();
    check_dust_validity(dt_next_);
  }

  Diagnostics diagnostics() const override {
    const auto t = diagnostic_terms<D>(
        f_, [&](FieldRef f, int c) { return f.valid() ? ps_.data(f, c) : nullptr; },
        dust_.two_fluid() ? ps_.itype.data() : nullptr, mhd_.enabled, ext_);
    const std::size_t n = ps_.size();
    DiagnosticScene sc{n, time_, dt_next_, dust_.two_fluid(), mhd_.enabled, double(p_.alpha)};
    // sums in double whatever the working precision, in fixed blocks (reproducible)
    return collect_diagnostics<D>(t, sc, [&](const loops::DiagnosticTerm<D>& term, DiagnosticOp op) {
      if (op == DiagnosticOp::Min)
        return parallel_reduce<Min<double>>(ex_, "diag::sums", n, [&](std::size_t i, double& s) { s = std::min(s, term.value(i)); });
      if (op == DiagnosticOp::Max)
        return parallel_reduce<Max<double>>(ex_, "diag::sums", n, [&](std::size_t i, double& s) { s = std::max(s, term.value(i)); });
      return parallel_reduce<Sum<double>>(ex_, "diag::sums", n, [&](std::size_t i, double& s) { s += term.value(i); });
    });
  }

  // One pass over every written component, a block of particles at a time (each block reads its
  // components one after the other, so every read streams): the first non-finite value in field
  // order and, within its field and component, the lowest index is the one named, as a scan of
  // field after field would find it.
  void check_finite() const override {
    const std::size_t n = ps_.size();
    struct Comp {
      const Real* a;
      int field, comp;
    };
    std::vector<Comp> comps;
    for (std::size_t k = 0; k < ps_.nfields(); ++k) {
      const FieldRef f = ps_.handle(static_cast<int>(k));
      const FieldInfo& info = ps_.info(f);
      if (!info.output && !info.restart) continue;
      for (int c = 0; c < f.ncomp; ++c) comps.push_back({ps_.data(f, c), static_cast<int>(k), c});
    }
    if (n == 0 || comps.empty()) return;
    constexpr std::size_t blk = 256;
    const std::size_t nb = (n + blk - 1) / blk, nc = comps.size();
    const Comp* cp = comps.data();
    // (component, particle) of the first bad value of each block, as c * n + i; n * nc: none
    std::vector<std::size_t> first(nb);
    std::size_t* fp = first.data();
    // |x| <= max is false for infinities and NaN alone; summed branch-free over a block it vectorises
    const auto finite = [](Real x) { return std::fabs(x) <= std::numeric_limits<Real>::max(); };
    parallel_for(ex_, "step::check_finite", nb, [=](std::size_t b) {
      const std::size_t i0 = b * blk, i1 = std::min(n, i0 + blk);
      std::size_t found = n * nc;
      for (std::size_t c = 0; c < nc && found == n * nc; ++c) {
        const Real* a = cp[c].a;
        int ok = 1;
        for (std::size_t i = i0; i < i1; ++i) ok &= finite(a[i]);
        if (ok) continue;
        for (std::size_t i = i0; i < i1; ++i)
          if (!finite(a[i])) {
            found = c * n + i;
            break;
          }
      }
      fp[b] = found;
    });
    const std::size_t bad = *std::min_element(first.begin(), first.end());
    if (bad == n * nc) return;
    const Comp& c = comps[bad / n];
    const std::size_t i = bad % n;
    std::ostringstream os;
    os.precision(10);
    os << "non-finite value " << c.a[i] << " in field '" << ps_.info(ps_.handle(c.field)).name << "' (component "
       << c.comp << ") of particle " << ps_.id[i] << " at t = " << time_ << " (step " << nsteps_ << ")";
    throw NonFiniteError(os.str());
  }

 private:
  // Particle types for the loops that must tell the phases apart (two-fluid only).
  const std::int8_t* types() const { return dust_.two_fluid() ? ps_.itype.data() : nullptr; }

  // A half kick: the one that opens a step (closing = false) or the one that closes it, after the
  // force evaluation.
  void kick(Real hdt, bool closing) {
    const std::size_t n = ps_.size();
    if (!fixed_) {
      Real* v[D];
      const Real* a[D];
      for (int d = 0; d < D; ++d) {
        v[d] = ps_.data(f_.v, d);
        a[d] = ps_.data(f_.a, d);
      }
      parallel_for(ex_, "step::kick", n, [=](std::size_t i) {
        for (int d = 0; d < D; ++d) v[d][i] += hdt * a[d][i];
      });
      if (drag_rate_.valid()) implicit_drag(hdt);
      if (drag_slope_.valid() && closing) drag_work();
    }
    if (f_.u.valid()) {
      Real* u = ps_.data(f_.u);
      const Real* du = ps_.data(f_.dudt);
      if (drag_slope_.valid()) {
        // the explicit drag's heating grows along the kick as the velocities move (TwoFluidDragFunctor)
        const Real* q1 = ps_.data(drag_slope_);
        const Real c = (closing ? -hdt : hdt) * hdt / 2;
        parallel_for(ex_, "step::kick", n, [=](std::size_t i) {
          u[i] += hdt * du[i];
          u[i] += c * q1[i];
        });
      } else {
        parallel_for(ex_, "step::kick", n, [=](std::size_t i) { u[i] += hdt * du[i]; });
      }
    }
    if (mhd_.enabled) {
      auto kick1 = [&](FieldRef y, FieldRef dy, int c) {
        Real* yy = ps_.data(y, c);
        const Real* dd = ps_.data(dy, c);
        parallel_for(ex_, "mhd::kick", n, [=](std::size_t i) { yy[i] += hdt * dd[i]; });
      };
      for (int c = 0; c < 3; ++c) kick1(f_.B, f_.dB, c);
      kick1(f_.psi, f_.dpsi, 0);
      if (!fixed_)
        for (int c = 0; c < 3 - D; ++c) kick1(f_.vout, f_.aout, c);
    }
    if (f_.ddustevol.valid()) {
      Real* e = ps_.data(f_.dustevol);
      const Real* de = ps_.data(f_.ddustevol);
      parallel_for(ex_, "dust::kick", n, [=](std::size_t i) { e[i] += hdt * de[i]; });
    }
    if (f_.deltav.valid())
      for (int d = 0; d < D; ++d) decay_deltav(ps_.data(f_.deltav, d), ps_.data(f_.deltav, d), ps_.data(f_.ddeltav, d), hdt);
  }

  // Delta v over tau with the stiff drag exact: dDv/dt = F - Dv/t_s gives
  // Dv(tau) = Dv e^{-tau/t_s} + F t_s (1 - e^{-tau/t_s}), so dt is not bound by t_s and the
  // terminal velocity F t_s is reached when t_s << dt (Laibe & Price 2014a; PHYSICS.md section 3).
  void decay_deltav(Real* out, const Real* in, const Real* F, Real tau) {
    parallel_for(ex_, "dust::deltav", ps_.size(), loops::DecayDeltav{out, in, F, ps_.data(f_.tstop), tau});
  }

  // Predicted velocity and energy at the end of the step, used in velocity-dependent terms.
  void copy_predictor(Real hdt) {
    const std::size_t n = ps_.size();
    Real* vp[D];
    const Real* v[D];
    const Real* a[D];
    for (int d = 0; d < D; ++d) {
      vp[d] = ps_.data(f_.vpred, d);
      v[d] = ps_.data(f_.v, d);
      a[d] = ps_.data(f_.a, d);
    }
    const bool fixed = fixed_;
    parallel_for(ex_, "step::predict", n, [=](std::size_t i) {
      for (int d = 0; d < D; ++d) vp[d][i] = fixed ? v[d][i] : v[d][i] + hdt * a[d][i];
    });
    if (f_.u.valid()) {
      Real* up = ps_.data(f_.upred);
      const Real* u = ps_.data(f_.u);
      const Real* du = ps_.data(f_.dudt);
      parallel_for(ex_, "step::predict", n, [=](std::size_t i) { up[i] = u[i] + hdt * du[i]; });
    }
    if (mhd_.enabled) {
      auto pred1 = [&](FieldRef yp, FieldRef y, FieldRef dy, int c, bool move) {
        Real* out = ps_.data(yp, c);
        const Real* yy = ps_.data(y, c);
        const Real* dd = ps_.data(dy, c);
        parallel_for(ex_, "mhd::predict", n, [=](std::size_t i) { out[i] = move ? yy[i] + hdt * dd[i] : yy[i]; });
      };
      for (int c = 0; c < 3; ++c) pred1(f_.Bpred, f_.B, f_.dB, c, true);
      pred1(f_.psipred, f_.psi, f_.dpsi, 0, true);
      for (int c = 0; c < 3 - D; ++c) pred1(f_.voutpred, f_.vout, f_.aout, c, !fixed_);
    }
    if (f_.dustpred.valid()) {
      Real* ep = ps_.data(f_.dustpred);
      const Real* e = ps_.data(f_.dustevol);
      const Real* de = f_.ddustevol.valid() ? ps_.data(f_.ddustevol) : nullptr;
      parallel_for(ex_, "dust::predict", n, [=](std::size_t i) { ep[i] = de ? e[i] + hdt * de[i] : e[i]; });
    }
    if (f_.deltav.valid())
      for (int d = 0; d < D; ++d)
        decay_deltav(ps_.data(f_.deltavpred, d), ps_.data(f_.deltav, d), ps_.data(f_.ddeltav, d), hdt);
  }

  // The cached list stays complete while every particle satisfies
  // R h_a + |dx_a - dx_b| <= rlist_a for every b that can be within R max(h_a, h_b) now (dx:
  // displacement since the build): such a pair was then within rlist of the particle with the
  // larger h. |dx_a - dx_b| is bounded first by |dx_a| + max |dx| (cheap), and where that fails,
  // relative to the bulk motion and to the neighbourhood (step_loops.hpp, RelativeListSlack).
  // rvalid keeps rlist less the bound, the radius the density iteration may grow R h to.
  bool list_valid() {
    if (rebuild_next_ || !p_.cache_neighbours) return false;
    const std::size_t n = ps_.size();
    loops::Displacement<D> disp;
    for (int d = 0; d < D; ++d) {
      disp.x[d] = ps_.data(f_.x, d);
      disp.xb[d] = ps_.data(f_.xbuild, d);
    }
    disp.box = box_;
    const Real* h = ps_.data(f_.h);
    const Real* rl = ps_.data(f_.rlist);
    Real* rv = ps_.data(f_.rvalid);
    const Real R = kernel_radius(p_.kernel);
    ++steps_on_list_;
    const Real maxabs = parallel_reduce<Max<Real>>(ex_, "neigh::check", n,
                                                   [=](std::size_t i, Real& s) { s = std::max(s, disp.value(i)); });
    if (!(maxabs <= loops::kRealBig)) return false;  // a NaN or infinite position: the rebuild names it
    const loops::AbsoluteListSlack<D> ab{disp, h, rl, R, maxabs, nullptr, rv};
    const Real worst_abs = parallel_reduce<Max<Real>>(ex_, "neigh::check", n,
                                                      [=](std::size_t i, Real& s) { s = std::max(s, ab.slack(i)); });
    if (worst_abs <= 0) return true;
    if (!probe_relative(skin_, p_.skin, fast_checks_)) return false;

    // the reference displacement, the centre of the displacements' bounding box, and the
    // shortest rlist, in one pass
    const typename DisplacementBox::value_type db = parallel_reduce<DisplacementBox>(ex_, "neigh::check", n, [=](std::size_t i, auto& s) {
      for (int d = 0; d < D; ++d) {
        const Real dx = box_.wrap_dx(d, disp.x[d][i] - disp.xb[d][i]);
        s.lo[d] = std::min(s.lo[d], dx);
        s.hi[d] = std::max(s.hi[d], dx);
      }
      s.lo[D] = std::min(s.lo[D], rl[i]);
    });
    for (int d = 0; d < D; ++d) disp.u[d] = Real(0.5) * (db.lo[d] + db.hi[d]);
    const Real rlmin = db.lo[D];
    const Real maxdisp = parallel_reduce<Max<Real>>(ex_, "neigh::check", n,
                                                    [=](std::size_t i, Real& s) { s = std::max(s, disp.value(i)); });
    loops::RelativeListSlack<D> sl = relative_slack(disp, maxdisp, rlmin);
    sl.valid = rv;
    const Real worst = parallel_reduce<Max<Real>>(ex_, "neigh::check", n,
                                                  [=](std::size_t i, Real& s) { s = std::max(s, sl.slack(i)); });
    if (worst > 0) {
      // how far pairs have approached since the build, per step, in units of R h
      const loops::ListApproach ap{rl, rv, h, R, nullptr};
      const Real q = parallel_reduce<Max<Real>>(ex_, "neigh::check", n,
                                                [=](std::size_t i, Real& s) { s = std::max(s, ap.value(i)); });
      adapt_skin(q / Real(steps_on_list_));
    }
    return worst <= 0;
  }

  // The reducer of the displacements' bounding box (lo[0, D), hi[0, D)) and the shortest rlist (lo[D]).
  struct DisplacementBox {
    struct value_type {
      Real lo[D + 1], hi[D];
    };
    static value_type identity() {
      value_type v;
      for (int d = 0; d <= D; ++d) v.lo[d] = std::numeric_limits<Real>::max();
      for (int d = 0; d < D; ++d) v.hi[d] = std::numeric_limits<Real>::lowest();
      return v;
    }
    static void join(value_type& a, const value_type& b) {
      for (int d = 0; d <= D; ++d) a.lo[d] = std::min(a.lo[d], b.lo[d]);
      for (int d = 0; d < D; ++d) a.hi[d] = std::max(a.hi[d], b.hi[d]);
    }
  };

  // The displacement box of each cell of the list's grid (loops::CellDisplacementBox) united over
  // blocks of cells (loops::CellWindowUnion, one pass per dimension), and the slack body that
  // unites the blocks within each particle's reach.
  loops::RelativeListSlack<D> relative_slack(const loops::Displacement<D>& disp, Real maxdisp, Real rlmin) {
    const CellGrid<D>& g = list_.grid();
    const std::size_t nc = g.ncells();
    for (auto& a : cell_box_) a.resize(nc);
    loops::CellDisplacementBox<D> cb;
    loops::RelativeListSlack<D> sl;
    for (int d = 0; d < D; ++d) {
      cb.x[d] = sl.x[d] = disp.x[d];
      cb.xb[d] = sl.xb[d] = disp.xb[d];
      sl.u[d] = disp.u[d];
      cb.lo[d] = cell_box_[d].data();
      cb.hi[d] = cell_box_[D + d].data();
    }
    cb.box = sl.box = box_;
    cb.start = list_.cell_starts();
    cb.parts = list_.cell_particles();
    parallel_for(ex_, "neigh::check", nc, cb);
    loops::window_widths(g, rlmin + 2 * maxdisp, sl.width);
    loops::unite_blocks(g, cell_box_, sl, [&](const loops::CellWindowUnion<D>& wu) { parallel_for(ex_, "neigh::check", nc, wu); });
    sl.grid = g;
    sl.h = ps_.data(f_.h);
    sl.rlist = ps_.data(f_.rlist);
    sl.R = kernel_radius(p_.kernel);
    sl.maxdisp = maxdisp;
    sl.r = 2 * maxdisp;
    sl.out = nullptr;
    return sl;
  }

  // The skin of the next list. The configured skin (neighbours.skin) buys steps without a
  // rebuild while pairs approach by less than skin R h in total; where the flow outruns it (pairs
  // approach by more than half of it in one step: on the Orszag-Tang slab 0.06-0.1 R h) the
  // list is rebuilt every step whatever the skin, and every loop would pay for the larger list for
  // nothing: the next list then takes skin_fast, just enough for h to grow within one density
  // iteration. Decided from positions only, so every backend and thread count (and a restart,
  // which starts again from the configured skin, as the run it continues does after writing
  // the snapshot) builds the same lists.
  void adapt_skin(Real per_step) { skin_ = next_skin(per_step, p_.skin); }

  void rebuild() {
    check_finite();  // a NaN position or h would otherwise surface as a neighbour-search error
    const std::size_t n = ps_.size();
    const Real R = kernel_radius(p_.kernel);
    const Real fac = R * (1 + (p_.cache_neighbours ? skin_ : Real(0)));
    steps_on_list_ = 0;
    auto positions = [&](const Real* x[D]) {
      for (int d = 0; d < D; ++d) x[d] = ps_.data(f_.x, d);
    };
    {
      Real* rl = ps_.data(f_.rlist);
      const Real* h = ps_.data(f_.h);
      parallel_for(ex_, "neigh::radius", n, [=](std::size_t i) { rl[i] = fac * h[i]; });
    }
    const Real* x[D];
    positions(x);
    const CellGrid<D> grid = NeighbourList<D>::make_grid(ex_, x, ps_.data(f_.rlist), n, box_);
    // two-fluid: gas before dust, so each sorted list holds one phase after the other
    const std::vector<LocalIndex> order = NeighbourList<D>::morton_order(ex_, x, n, grid, types());
    {
      ScopedTimer t(ex_.profiler(), "neigh::reorder");
      ps_.permute(ex_, order);
    }
    ngas_ = 0;
    if (types()) {
      const std::int8_t* ty = types();
      while (ngas_ < n && ty[ngas_] == 1) ++ngas_;
    }
    positions(x);
    list_.build(ex_, x, ps_.data(f_.rlist), n, box_);
    for (int d = 0; d < D; ++d) {
      Real* xb = ps_.data(f_.xbuild, d);
      const Real* xd = x[d];
      parallel_for(ex_, "neigh::radius", n, [=](std::size_t i) { xb[i] = xd[i]; });
    }
    {
      Real* rv = ps_.data(f_.rvalid);
      const Real* rl = ps_.data(f_.rlist);
      parallel_for(ex_, "neigh::radius", n, [=](std::size_t i) { rv[i] = rl[i]; });
    }
    npairs_ = list_.total();
    ++nrebuilds_;
    rebuild_next_ = false;
  }

  void density() {
    const std::size_t n = ps_.size();
    std::vector<std::uint8_t> status(n);
    for (int attempt = 0;; ++attempt) {
      const bool ok = visit_kernel(p_.kernel, [&](auto kern) {
        using K = decltype(kern);
        DensityFunctor<D, K> fn;
        for (int d = 0; d < D; ++d) fn.x[d] = ps_.data(f_.x, d);
        fn.m = ps_.data(f_.m);
        fn.rlist = ps_.data(f_.rvalid);
        fn.off = list_.offsets();
        fn.nbr = list_.indices();
        fn.box = box_;
        fn.hfact = p_.hfact;
        fn.tol = p_.tol_h;
        fn.maxit = p_.max_h_iterations;
        fn.h = ps_.data(f_.h);
        fn.rho = ps_.data(f_.rho);
        fn.omega = ps_.data(f_.omega);
        fn.status = status.data();
        fn.type = types();
        fn.ngas = ngas_;
#if defined(MOTE_HAVE_TRANSPOSE8) || defined(MOTE_HAVE_TRANSPOSE4)
        if (fn.reads_xm(fn.type, fn.ngas)) {  // (x, m) as one record per particle for the SIMD gather
          density_pack_.resize(4 * n);
          Real* xm = density_pack_.data();
          const Real* xs[D];
          for (int d = 0; d < D; ++d) xs[d] = fn.x[d];
          const Real* ms = fn.m;
          parallel_for(ex_, "hydro::pack", n, [=](std::size_t a) {
            for (int d = 0; d < D; ++d) xm[4 * a + d] = xs[d][a];
            xm[4 * a + D] = ms[a];
            for (int s = D + 1; s < 4; ++s) xm[4 * a + s] = 0;
          });
          fn.xm = xm;
        }
#endif
        parallel_for(ex_, "hydro::density", n, fn);
        const std::uint8_t* st = status.data();
        const std::uint8_t worst = parallel_reduce<Max<std::uint8_t>>(
            ex_, "hydro::density", n, [=](std::size_t i, std::uint8_t& s) { s = std::max(s, st[i]); });
        if (worst == 2) {
          std::size_t i = 0;
          while (status[i] != 2) ++i;
          std::ostringstream os;
          os << "smoothing length of particle " << ps_.id[i] << " did not converge in "
             << p_.max_h_iterations << " iterations at t = " << time_ << " (h = " << ps_.data(f_.h)[i]
             << ")";
          throw NonFiniteError(os.str());
        }
        return worst == 0;
      });
      if (ok) return;
      if (attempt > 20) {
        std::size_t i = 0;
        while (status[i] != 1) ++i;
        std::ostringstream os;
        os << "neighbour list rebuilt 20 times within one density pass at t = " << time_
           << ": smoothing length of particle " << ps_.id[i] << " keeps growing (h = " << ps_.data(f_.h)[i]
           << ", list radius " << ps_.data(f_.rlist)[i] << ")";
        throw NonFiniteError(os.str());
      }
      rebuild();  // some h outgrew the cached list: rebuild with the new h and iterate again
    }
  }

  void velocity_derivs() {
    const std::size_t n = ps_.size();
    visit_kernel(p_.kernel, [&](auto kern) {
      VelocityDerivsFunctor<D, decltype(kern)> fn;
      for (int d = 0; d < D; ++d) {
        fn.x[d] = ps_.data(f_.x, d);
        fn.v[d] = ps_.data(f_.vpred, d);
      }
      fill_pair_inputs(fn);
      fn.divv = divv_new_.data();
      fn.curlv = f_.curlv.valid() ? ps_.data(f_.curlv) : nullptr;
      parallel_for(ex_, "hydro::divv", n, fn);
    });
  }

  // Viscosity switches (PHYSICS.md 1.3): Morris & Monaghan (1997) integrated implicitly over dt;
  // Cullen & Dehnen (2010) in the Phantom form, alpha_loc from -d(div v)/dt by time differencing.
  void update_switch(double dt) {
    const std::size_t n = ps_.size();
    Real* divv = ps_.data(f_.divv);
    const Real* dnew = divv_new_.data();
    if (f_.alpha.valid()) {
      Real* al = ps_.data(f_.alpha);
      const Real* h = ps_.data(f_.h);
      const Real* cs = ps_.data(f_.cs);
      const Real* curl = f_.curlv.valid() ? ps_.data(f_.curlv) : nullptr;
      parallel_for(ex_, "hydro::switch", n,
                   loops::ViscositySwitchUpdate{p_.visc_switch, p_.sigma_decay, p_.alpha_min, p_.alpha_max, al, h, cs,
                                                divv, dnew, curl, Real(dt)});
    }
    parallel_for(ex_, "hydro::divv", n, [=](std::size_t i) { divv[i] = dnew[i]; });
  }

  void eos() {
    EosFunctor fn{p_.eos, p_.gamma, p_.cs0, p_.q_cs, p_.r0, D,
                  ps_.data(f_.rho), f_.upred.valid() ? ps_.data(f_.upred) : nullptr,
                  ps_.data(f_.x, 0), D > 1 ? ps_.data(f_.x, 1) : nullptr,
                  ps_.data(f_.P), ps_.data(f_.cs)};
    fn.eps = f_.eps.valid() ? ps_.data(f_.eps) : nullptr;
    fn.type = types();
    parallel_for(ex_, "hydro::eos", ps_.size(), fn);
  }

  // One-fluid dust state at the predicted variable: eps (= s^2/rho with the sqrt variable).
  void dust_fraction() {
    if (!dust_.one_fluid()) return;
    const Real* ev = ps_.data(f_.dustpred);
    const Real* rho = ps_.data(f_.rho);
    Real* eps = ps_.data(f_.eps);
    const bool sq = dust_.diffuses() && dust_.sqrt_rho_eps;
    parallel_for(ex_, "dust::state", ps_.size(), loops::DustFraction{ev, rho, eps, sq});
  }
  // Stops the run where the full one fluid's eps has left [0, 1] (throw_dust_fraction_outside).
  void check_dust_fraction() const {
    const std::size_t n = ps_.size();
    const Real* eps = ps_.data(f_.eps);
    const int outside = parallel_reduce<Max<int>>(ex_, "dust::check", n, [=](std::size_t i, int& s) {
      if (eps[i] < 0 || eps[i] > 1) s = 1;
    });
    if (outside > 0) throw_dust_fraction_outside(ps_, f_, D, time_, nsteps_);
  }
  // Stopping time from the drag law (needs the gas sound speed).
  void dust_stopping_time() {
    if (!dust_.one_fluid()) return;
    const Real* eps = ps_.data(f_.eps);
    const Real* rho = ps_.data(f_.rho);
    const Real* cs = ps_.data(f_.cs);
    Real* ts = ps_.data(f_.tstop);
    // velocity-dependent laws use |Delta v| of the full one fluid (the terminal-velocity and
    // heavy-fluid methods take the linear limit)
    loops::StoppingTime<D> st;
    st.dust = dust_;
    st.eps = eps;
    st.rho = rho;
    st.cs = cs;
    for (int d = 0; d < D; ++d) st.dv[d] = f_.deltavpred.valid() ? ps_.data(f_.deltavpred, d) : nullptr;
    st.ts = ts;
    parallel_for(ex_, "dust::tstop", ps_.size(), st);
  }

  template <DustTerms Dust>
  void force_loop() {
    const std::size_t n = ps_.size();
    visit_kernel(p_.kernel, [&](auto kern) {
      HydroForceFunctor<D, decltype(kern), Dust> fn;
      for (int d = 0; d < D; ++d) {
        fn.x[d] = ps_.data(f_.x, d);
        fn.v[d] = ps_.data(f_.vpred, d);
        fn.acc[d] = ps_.data(f_.a, d);
      }
      fn.m = ps_.data(f_.m);
      fn.h = ps_.data(f_.h);
      fn.rho = ps_.data(f_.rho);
      fn.omega = ps_.data(f_.omega);
      fn.P = ps_.data(f_.P);
      fn.cs = mhd_.enabled ? ps_.data(f_.cfast) : ps_.data(f_.cs);  // signal speeds: the fast speed with a field
      fn.u = f_.upred.valid() ? ps_.data(f_.upred) : nullptr;
      fn.alpha = f_.alpha.valid() ? ps_.data(f_.alpha) : nullptr;
      fn.alpha_const = p_.alpha;
      fn.beta = p_.beta;
      fn.alpha_u = f_.u.valid() ? p_.alpha_u : Real(0);
      fn.off = list_.offsets();
      fn.nbr = list_.indices();
      fn.box = box_;
      fn.dudt = f_.dudt.valid() ? ps_.data(f_.dudt) : nullptr;
      fn.vsigmax = ps_.data(f_.vsig);
      fn.divv_out = f_.alpha.valid() ? nullptr : ps_.data(f_.divv);
      fn.type = types();
      fn.ngas = ngas_;
      if constexpr (Dust != DustTerms::None) {
        fn.eps = ps_.data(f_.eps);
        fn.tstop = ps_.data(f_.tstop);
        fn.sdust = ps_.data(f_.dustpred);
        fn.divv = ps_.data(f_.divv);
        fn.ddust = f_.ddustevol.valid() ? ps_.data(f_.ddustevol) : nullptr;
        if (f_.deltav.valid())
          for (int d = 0; d < D; ++d) {
            fn.dv[d] = ps_.data(f_.deltavpred, d);
            fn.ddv[d] = ps_.data(f_.ddeltav, d);
          }
      }
#if MOTE_HAVE_SIMD
      if constexpr (Dust != DustTerms::Full) {
        // the SIMD pair loop reads packed neighbour records (one per particle, rebuilt here)
        pack_.resize(n * fn.stride);
        Real* out = pack_.data();
        parallel_for(ex_, "hydro::pack", n, [fn, out](std::size_t a) { fn.pack(a, out); });
        fn.rec = out;
        if (mhd_.enabled) {
          // the MHD terms ride on the same pair loop, reading their own records alongside
          HydroMhdForceFunctor<D, decltype(kern), Dust> both{fn, mhd_functor(kern)};
          mhd_pack_.resize(n * both.mhd.stride);
          Real* mout = mhd_pack_.data();
          const auto& mf = both.mhd;
          parallel_for(ex_, "mhd::pack", n, [mf, mout](std::size_t a) { mf.pack(a, mout); });
          both.mhd.rec = mout;
          parallel_for(ex_, "hydro+mhd::force", n, both);
          return;
        }
      }
#endif
      parallel_for(ex_, Dust == DustTerms::None ? "hydro::force" : "hydro+dust::force", n, fn);
    });
  }

  // The inputs both two-fluid drag functors share (same member names), with velocities v.
  template <class F>
  void fill_drag_inputs(F& fn, FieldRef v) {
    for (int d = 0; d < D; ++d) {
      fn.x[d] = ps_.data(f_.x, d);
      fn.v[d] = ps_.data(v, d);
    }
    fn.m = ps_.data(f_.m);
    fn.h = ps_.data(f_.h);
    fn.rho = ps_.data(f_.rho);
    fn.cs = ps_.data(f_.cs);
    fn.type = ps_.itype.data();
    fn.ngas = ngas_;
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.dust = dust_;
    fn.sigma_d = sigma_drag_;
    fn.tsmin = ps_.data(f_.tstop);
  }

  // Implicit two-fluid drag over tau (ImplicitDragFunctor): rates, the update into vpred (free
  // during a kick), the heating from v and vpred, then vpred copied back into v.
  void implicit_drag(Real tau) {
    const std::size_t n = ps_.size();
    visit_kernel(p_.kernel, [&](auto kern) {
      ImplicitDragFunctor<D, decltype(kern)> fn;
      fill_drag_inputs(fn, f_.v);
      for (int d = 0; d < D; ++d) fn.vnew[d] = ps_.data(f_.vpred, d);
      fn.tau = tau;
      fn.rate = ps_.data(drag_rate_);
      fn.u = f_.u.valid() ? ps_.data(f_.u) : nullptr;
      using Fn = decltype(fn);
      for (auto pass : {Fn::Rate, Fn::Update, Fn::Heat}) {
        if (pass == Fn::Heat && !fn.u) break;  // an isothermal gas has no heating
        fn.pass = pass;
        parallel_for(ex_, pass == Fn::Heat ? "dust::drag_heat" : "dust::drag_implicit", n, fn);
      }
    });
    for (int d = 0; d < D; ++d) std::copy(ps_.data(f_.vpred, d), ps_.data(f_.vpred, d) + n, ps_.data(f_.v, d));
  }

  // The explicit drag's heating over the kicks around the force evaluation just made: the drag
  // functor's work pass, from v* (vpred, the records), the velocities after the closing kick and the
  // accelerations.
  void drag_work() {
    visit_kernel(p_.kernel, [&](auto kern) {
      TwoFluidDragFunctor<D, decltype(kern)> fn;
      fill_drag_inputs(fn, f_.vpred);
      for (int d = 0; d < D; ++d) {
        fn.acc[d] = ps_.data(f_.a, d);
        fn.v1[d] = ps_.data(f_.v, d);
      }
      fn.dudt = ps_.data(f_.dudt);
      fn.work = true;
      fn.q1 = ps_.data(drag_slope_);
#if MOTE_HAVE_SIMD
      using Rec = HydroForceFunctor<D, decltype(kern), DustTerms::None>;
      if (pack_.size() == ps_.size() * Rec::stride) fn.rec = pack_.data();  // the force loop's (x, v*, h, rho, c_s)
#endif
      parallel_for(ex_, "dust::drag_heat", ps_.size(), fn);
    });
  }

  // Two-fluid drag between gas and dust particles, added to the hydro accelerations (and its heating
  // rate at v* to du/dt where drag_work does not heat: dust.drag_heating = rate, fixed particles).
  void drag_loop() {
    visit_kernel(p_.kernel, [&](auto kern) {
      TwoFluidDragFunctor<D, decltype(kern)> fn;
      fill_drag_inputs(fn, f_.vpred);
      for (int d = 0; d < D; ++d) fn.acc[d] = ps_.data(f_.a, d);
      fn.dudt = f_.dudt.valid() && !drag_slope_.valid() ? ps_.data(f_.dudt) : nullptr;
#if MOTE_HAVE_SIMD
      // the records the force loop has just packed (same x, v*, h, rho, c_s)
      using Rec = HydroForceFunctor<D, decltype(kern), DustTerms::None>;
      if (pack_.size() == ps_.size() * Rec::stride) fn.rec = pack_.data();
#endif
      parallel_for(ex_, "dust::drag", ps_.size(), fn);
    });
  }

  void force() {
    const std::size_t n = ps_.size();
    if (mhd_.enabled) mhd_factors();
    switch (dust_.method) {
      case DustMethod::None: force_loop<DustTerms::None>(); break;
      case DustMethod::TwoFluid:
        force_loop<DustTerms::None>();
        if (!dust_.implicit_drag) drag_loop();  // implicit: applied in the kicks instead
        break;
      case DustMethod::HeavyFluid: force_loop<DustTerms::HeavyFluid>(); break;
      case DustMethod::OneFluid: force_loop<DustTerms::Full>(); break;
      case DustMethod::TerminalVelocity:
        if (dust_.sqrt_rho_eps) force_loop<DustTerms::DiffuseSqrt>();
        else force_loop<DustTerms::DiffuseEps>();
        break;
    }
    if (mhd_.enabled) mhd_loop();
    if (ext_.any()) {
      loops::ExternalForce<D> ef;
      ef.ext = ext_;
      for (int d = 0; d < D; ++d) {
        ef.x[d] = ps_.data(f_.x, d);
        ef.a[d] = ps_.data(f_.a, d);
      }
      parallel_for(ex_, "external::force", n, ef);
    }
  }

  // The inputs every pair loop over the list shares (same member names in each functor).
  template <class F>
  void fill_pair_inputs(F& fn) const {
    fn.m = ps_.data(f_.m);
    fn.h = ps_.data(f_.h);
    fn.rho = ps_.data(f_.rho);
    fn.omega = ps_.data(f_.omega);
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.type = types();
    fn.ngas = ngas_;
  }

  // Fast magnetosonic speed per particle, sqrt(c_s^2 + |B|^2/rho) (the signal speed of the
  // viscosity and the Courant step), and the cleaning speed c_h = overclean * its maximum.
  void fast_speed() {
    const std::size_t n = ps_.size();
    const Real* cs = ps_.data(f_.cs);
    const Real* rho = ps_.data(f_.rho);
    const Real* B[3] = {ps_.data(f_.Bpred, 0), ps_.data(f_.Bpred, 1), ps_.data(f_.Bpred, 2)};
    Real* cf = ps_.data(f_.cfast);
    parallel_for(ex_, "mhd::fast", n, loops::FastSpeed{cs, rho, {B[0], B[1], B[2]}, cf});
    const double cmax = parallel_reduce<Max<double>>(ex_, "mhd::fast", n, [=](std::size_t i, double& s) { s = std::max(s, double(cf[i])); });
    ch_ = Real(mhd_.overclean * cmax);
  }

  // Per particle 1/(Omega rho^2) and 1/h for the MHD pair loop (no division per pair).
  void mhd_factors() {
    const std::size_t n = ps_.size();
    alpha_new_.resize(n);
    rfac_.resize(n);
    hinv_.resize(n);
    const Real* h = ps_.data(f_.h);
    const Real* rho = ps_.data(f_.rho);
    const Real* om = ps_.data(f_.omega);
    parallel_for(ex_, "mhd::factors", n, loops::MhdFactors{h, rho, om, rfac_.data(), hinv_.data()});
  }

  template <class K>
  MhdForceFunctor<D, K> mhd_functor(K) {
    MhdForceFunctor<D, K> fn;
    for (int d = 0; d < D; ++d) fn.x[d] = ps_.data(f_.x, d);
    for (int i = 0; i < 3; ++i) {
      fn.v[i] = i < D ? ps_.data(f_.vpred, i) : ps_.data(f_.voutpred, i - D);
      fn.acc[i] = i < D ? ps_.data(f_.a, i) : ps_.data(f_.aout, i - D);
      fn.B[i] = ps_.data(f_.Bpred, i);
      fn.dB[i] = ps_.data(f_.dB, i);
      fn.curlB[i] = ps_.data(f_.curlB, i);
    }
    fn.psi = ps_.data(f_.psipred);
    fill_pair_inputs(fn);
    fn.cfast = ps_.data(f_.cfast);
    fn.divv = ps_.data(f_.divv);
    fn.alpha_in = mhd_.resistivity == Resistivity::Switch ? ps_.data(f_.alphaB) : nullptr;
    fn.rfac = rfac_.data();
    fn.hinv = hinv_.data();
    fn.ch = ch_;
    fn.p = mhd_;
    fn.dpsi = ps_.data(f_.dpsi);
    fn.divB = ps_.data(f_.divB);
    fn.alpha_out = alpha_new_.data();
    fn.dudt = f_.dudt.valid() ? ps_.data(f_.dudt) : nullptr;
    fn.eps = f_.eps.valid() ? ps_.data(f_.eps) : nullptr;
    if (dust_.full_one_fluid()) {
      for (int d = 0; d < D; ++d) {
        fn.deltav[d] = ps_.data(f_.deltavpred, d);
        fn.ddeltav[d] = ps_.data(f_.ddeltav, d);
      }
    }
    return fn;
  }

  // Whether the MHD pair terms ride on the hydro SIMD loop (force_loop): with SIMD, for every dust
  // form but the full one fluid, whose hydro loop is scalar.
  bool mhd_rides_on_hydro() const { return MOTE_HAVE_SIMD && !dust_.full_one_fluid(); }

  // The MHD terms: alone and scalar unless they rode on the hydro SIMD loop, then the switch,
  // and the non-ideal terms.
  void mhd_loop() {
    const std::size_t n = ps_.size();
    if (!mhd_rides_on_hydro())
      visit_kernel(p_.kernel, [&](auto kern) { parallel_for(ex_, "mhd::force", n, mhd_functor(kern)); });
    // the switch of the next evaluation (read by every pair of this one, so written after it)
    std::copy(alpha_new_.begin(), alpha_new_.end(), ps_.data(f_.alphaB));
    // non-ideal terms, -curl E (Hall always; Ohmic and ambipolar here unless they are
    // super-time-stepped), from J = curl B of every particle, which the MHD loop has just written
    if (mhd_.nonideal()) {
      nonideal_coefficients(f_.Bpred);
      Real* dB[3] = {ps_.data(f_.dB, 0), ps_.data(f_.dB, 1), ps_.data(f_.dB, 2)};
      nonideal_rates(f_.Bpred, !mhd_.sts, true, dB, f_.dudt.valid() ? ps_.data(f_.dudt) : nullptr, false);
    }
  }

  // eta_O, eta_H, eta_A per particle: constants, or the strong-coupling ambipolar form
  // eta_A = |B|^2 / (gamma_AD rho_i rho)
  void nonideal_coefficients(FieldRef Bf) {
    const std::size_t n = ps_.size();
    const loops::NonIdealCoefficients fn{mhd_,
                                         {ps_.data(Bf, 0), ps_.data(Bf, 1), ps_.data(Bf, 2)},
                                         ps_.data(f_.rho),
                                         {ps_.data(f_.etaO), ps_.data(f_.etaH), ps_.data(f_.etaA)}};
    parallel_for(ex_, "mhd::eta", n, fn);
  }

  void current_density(FieldRef Bf) {
    visit_kernel(p_.kernel, [&](auto kern) {
      CurlBFunctor<D, decltype(kern)> fn;
      for (int d = 0; d < D; ++d) fn.x[d] = ps_.data(f_.x, d);
      for (int i = 0; i < 3; ++i) {
        fn.B[i] = ps_.data(Bf, i);
        fn.J[i] = ps_.data(f_.curlB, i);
      }
      fill_pair_inputs(fn);
      parallel_for(ex_, "mhd::current", ps_.size(), fn);
    });
  }

  void nonideal_rates(FieldRef Bf, bool ohm_ad, bool hall, Real* const dB[3], Real* dudt, bool assign) {
    visit_kernel(p_.kernel, [&](auto kern) {
      NonIdealFunctor<D, decltype(kern)> fn;
      for (int d = 0; d < D; ++d) fn.x[d] = ps_.data(f_.x, d);
      for (int i = 0; i < 3; ++i) {
        fn.B[i] = ps_.data(Bf, i);
        fn.J[i] = ps_.data(f_.curlB, i);
        fn.dB[i] = dB[i];
      }
      fn.eta[0] = ps_.data(f_.etaO);
      fn.eta[1] = ps_.data(f_.etaH);
      fn.eta[2] = ps_.data(f_.etaA);
      fn.ohm_ad = ohm_ad;
      fn.hall = hall;
      fill_pair_inputs(fn);
      fn.dudt = dudt;
      fn.assign = assign;
      fn.eps = f_.eps.valid() ? ps_.data(f_.eps) : nullptr;
      parallel_for(ex_, "mhd::nonideal", ps_.size(), fn);
    });
  }

  // The explicit step of the parabolic non-ideal terms, min_a c h_a^2 / (eta_O + eta_A)_a.
  double parabolic_timestep() const {
    const loops::NonIdealStep ns = nonideal_step(false, true);
    return parallel_reduce<Min<double>>(ex_, "mhd::timestep", ps_.size(),
                                        [=](std::size_t i, double& s) { s = std::min(s, ns.value(i)); });
  }
  loops::NonIdealStep nonideal_step(bool hall, bool parabolic) const {
    return {ps_.data(f_.h), {ps_.data(f_.etaO), ps_.data(f_.etaH), ps_.data(f_.etaA)}, double(mhd_.c_nonideal), hall, parabolic,
            nullptr};
  }

  // Super-time-stepping of the Ohmic and ambipolar terms over dt (Alexiades, Amiez & Gremaud
  // 1996; the substeps from sts_schedule, mhd/sts.hpp); each substep takes J and -curl E of the
  // current field (two neighbour passes) at fixed positions and h.
  void super_time_step(double dt) {
    const std::size_t n = ps_.size();
    nonideal_coefficients(f_.B);
    const StsSchedule sts = sts_schedule(dt, parabolic_timestep(), mhd_.sts_nu);
    sts_dB_.resize(3 * n);
    sts_du_.resize(n);
    Real* dB[3] = {sts_dB_.data(), sts_dB_.data() + n, sts_dB_.data() + 2 * n};
    Real* du = f_.u.valid() ? sts_du_.data() : nullptr;
    for (int j = 1; j <= sts.N; ++j) {
      const double tau = sts.tau(j);
      if (j > 1) nonideal_coefficients(f_.B);
      current_density(f_.B);
      nonideal_rates(f_.B, true, false, dB, du, true);
      const Real t = Real(tau);
      for (int c = 0; c < 3; ++c) {
        Real* B = ps_.data(f_.B, c);
        const Real* d = dB[c];
        parallel_for(ex_, "mhd::sts", n, [=](std::size_t i) { B[i] += t * d[i]; });
      }
      if (du) {
        Real* u = ps_.data(f_.u);
        parallel_for(ex_, "mhd::sts", n, [=](std::size_t i) { u[i] += t * du[i]; });
      }
      ++sts_substeps_;
    }
  }

  void derivs(double dt) {
    ++nderivs_;
    divv_new_.resize(ps_.size());
    if (!list_valid()) rebuild();
    density();
    // A viscosity switch needs div v before the force loop; otherwise the force loop's own pdV
    // sum gives it at no cost.
    if (f_.alpha.valid()) velocity_derivs();
    dust_fraction();
    if (dust_.full_one_fluid()) check_dust_fraction();
    eos();  // sound speed is needed by the switch
    if (mhd_.enabled) fast_speed();
    dust_stopping_time();
    if (f_.alpha.valid()) update_switch(dt);
    force();
  }

  // Removes the particles inside external.accretion_radius of the point mass (an inner boundary,
  // so gas spiralling onto the star does not drive the time step to zero). Their mass is counted
  // in accreted_mass(); the order of the survivors is kept, so the result does not depend on the
  // execution space.
  void accrete() {
    if (!ext_.point_mass || !(ext_.accretion_radius > 0)) return;
    const std::size_t n = ps_.size();
    loops::Accreted<D> acc;
    acc.ext = ext_;
    for (int d = 0; d < D; ++d) acc.x[d] = ps_.data(f_.x, d);
    acc.out = nullptr;
    const std::size_t count = parallel_reduce<Sum<std::size_t>>(
        ex_, "external::accrete", n, [=](std::size_t i, std::size_t& c) { c += acc.inside(i) ? 1 : 0; });
    if (count == 0) return;
    if (count == n) throw_every_particle_accreted(ext_, n, time_, nsteps_);
    std::vector<LocalIndex> order = accretion_order(n, [&](std::size_t i) { return acc.inside(i); },
                                                    ps_.data(f_.m), accreted_mass_, naccreted_);
    ps_.permute(order);
    ps_.resize(n - count);
    force_rebuild();
  }

  // dt = min_a min(C_cour h_a / vsig_a, C_force sqrt(h_a/|a_a|)); a step that collapses to zero
  // (overflowing accelerations) stops the run instead of looping forever.
  double timestep() {
    const double dt = timestep_raw();
    if (!(dt > 0) || !std::isfinite(dt)) {
      std::ostringstream os;
      os << "time step collapsed to " << dt << " at t = " << time_ << " (step " << nsteps_ << ")";
      throw NonFiniteError(os.str());
    }
    return dt;
  }
  double timestep_raw() {
    const std::size_t n = ps_.size();
    const Real* h = ps_.data(f_.h);
    loops::StepLimit<D> sl;
    sl.h = h;
    sl.vsig = ps_.data(f_.vsig);
    for (int d = 0; d < D; ++d) sl.a[d] = ps_.data(f_.a, d);
    sl.c_cour = p_.c_cour;
    sl.c_force = p_.c_force;
    sl.ch = mhd_.enabled && mhd_.cleaning ? double(ch_) : 0.0;  // the cleaning waves travel at c_h everywhere
    sl.fixed = fixed_;
    sl.out = nullptr;  // reduced here
    double dt = parallel_reduce<Min<double>>(ex_, "step::timestep", n,
                                             [=](std::size_t i, double& s) { s = std::min(s, sl.value(i)); });
    if (dust_.two_fluid() && !dust_.implicit_drag) {
      const Real* ts = ps_.data(f_.tstop);
      const double tsmin = parallel_reduce<Min<double>>(ex_, "dust::timestep", n,
                                                        [=](std::size_t i, double& s) { s = std::min(s, double(ts[i])); });
      dt = std::min(dt, double(dust_.c_drag) * tsmin);
    }
    if (mhd_.enabled && mhd_.nonideal()) {
      // dt < c h^2 / eta: Hall always, Ohmic and ambipolar unless super-time-stepped
      const loops::NonIdealStep ns = nonideal_step(true, !mhd_.sts);
      dt = std::min(dt, parallel_reduce<Min<double>>(ex_, "mhd::timestep", n,
                                                     [=](std::size_t i, double& s) { s = std::min(s, ns.value(i)); }));
    }
    if (dust_.diffuses()) {
      const double dtd = diffusion_timestep();
      if (dtd < dt) ++validity_.steps_diffusion_limited;
      dt = std::min(dt, dtd);
    }
    return dt;
  }

  // Terminal-velocity approximation: dt < c_diff h^2 / (eps t_s c_s^2) (PHYSICS.md section 4).
  double diffusion_timestep() const {
    const loops::DiffusionStep ds{ps_.data(f_.h), ps_.data(f_.eps), ps_.data(f_.tstop), ps_.data(f_.cs), double(dust_.c_diff),
                                  nullptr};
    return parallel_reduce<Min<double>>(ex_, "dust::timestep", ps_.size(),
                                        [=](std::size_t i, double& s) { s = std::min(s, ds.value(i)); });
  }

  // Counts where the terminal-velocity approximation is used outside its validity: t_s above dt.
  void check_dust_validity(double dt) {
    if (!dust_.diffuses()) return;
    const std::size_t n = ps_.size();
    const loops::StoppingTimeOverStep ts{ps_.data(f_.tstop), dt, false, nullptr};
    const double tsmax = parallel_reduce<Max<double>>(ex_, "dust::validity", n,
                                                      [=](std::size_t i, double& s) { s = std::max(s, ts.value(i)); });
    validity_.max_ts_over_dt = std::max(validity_.max_ts_over_dt, tsmax / dt);
    if (tsmax > dt) {
      ++validity_.steps_ts_above_dt;
      const loops::StoppingTimeOverStep above{ps_.data(f_.tstop), dt, true, nullptr};
      validity_.particles_ts_above_dt = static_cast<long long>(parallel_reduce<Sum<double>>(
          ex_, "dust::validity", n, [=](std::size_t i, double& s) { s += above.value(i); }));
      if (validity_.time_first_violation < 0) validity_.time_first_violation = time_;
    }
  }

  HydroParams p_;
  DustParams dust_;
  Real sigma_drag_ = 0;  // double-hump normalisation (two-fluid)
  FieldRef drag_rate_;   // implicit two-fluid drag: relaxation rate per particle
  FieldRef drag_slope_;  // explicit two-fluid drag with u: the heating's change along a kick (q1)
  ExternalForces ext_;
  MhdParams mhd_;
  Real ch_ = 0;  // cleaning speed of the last evaluation
  aligned_vector<Real> alpha_new_, sts_dB_, sts_du_, rfac_, hinv_;
  ExecutionSpace ex_;
  bool fixed_;
  Box<D> box_;
  ParticleSet ps_;
  HydroFields f_;
  NeighbourList<D> list_;
  aligned_vector<Real> divv_new_;
  aligned_vector<Real> pack_;  // packed neighbour records of the SIMD force loop
  aligned_vector<Real> density_pack_;  // (x, m) records of the AVX-512 / AVX2 density gather
  aligned_vector<Real> mhd_pack_;  // and of the MHD terms riding on it
  Real skin_ = Real(0.1);          // the skin of the next list build (adapt_skin)
  std::vector<Real> cell_box_[4 * D];  // the relative list check's displacement boxes per cell (lo, hi; two sets)
  long long steps_on_list_ = 0;    // validity checks passed on the current list
  long long fast_checks_ = 0;      // failed absolute checks on skin_fast lists (probe_relative)
  LocalIndex ngas_ = 0;        // two-fluid: particles [0, ngas_) are gas after each rebuild (0: no phases)
  bool rebuild_next_ = true;
};

}  // namespace host_detail

template <int D>
std::unique_ptr<Solver> make_host_solver(const SolverConfig& config, const ExecutionSpace& ex) {
  return std::make_unique<host_detail::HydroSolver<D>>(config, ex);
}

}  // namespace mote
