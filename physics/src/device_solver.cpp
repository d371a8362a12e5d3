// DeviceSolver<D>: the kick-drift-kick step of HydroSolver run on the device (backend cuda), with
// every particle field resident in device memory between steps (device::ParticleFields).
//
// A host solver of the same configuration (make_solver on a CPU space) holds the set-up: its
// particle set is what callers fill and read, and initialise() runs there (one evaluation, the
// first time step, the refusals of the dust methods); the fields are then uploaded, and every
// step runs on the device — list check and rebuild (Morton reordering, list build), density and
// h, EOS, switches, the hydro, one-fluid dust and MHD force loops, kicks, drift, the time step —
// through the same loop bodies as the CPU (hydro/density.hpp, hydro/force.hpp, mhd/force.hpp,
// step_loops.hpp). The fields come back to the host particle set only when the host reads them:
// particles() (snapshots, analysis), and check_finite() where a value is not finite (for its
// message); diagnostics() (the log of every step) reduces on the device (diagnostics.hpp, the
// host's terms), and so do the checks. Until the upload (initialise(),
// or the first step after a restart) the host particle set is the state; after it, the device's.
//
// What the device step covers: every kernel; dust none, one_fluid (full), tva (terminal velocity,
// either variable, with its diffusion step and validity counts) and heavy; ideal MHD with
// cleaning and resistivity, and the non-ideal terms (Ohmic, Hall, ambipolar; the parabolic ones
// explicit or super-time-stepped); two-fluid dust (explicit or implicit drag); external forces and
// accretion.
//
// It is written for double precision (the device API's reductions, the device neighbour list); a
// float build (MOTE_USE_FLOAT) has no device backend (cmake/MoteOptions.cmake) and compiles only
// make_device_solver's refusal.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "device_solver.hpp"
#include "diagnostics.hpp"
#include "mote/backends/device.hpp"
#include "mote/backends/device_fields.hpp"
#include "mote/backends/device_for.hpp"
#include "mote/backends/device_neighbours.hpp"
#include "mote/physics/dust/two_fluid.hpp"
#include "mote/physics/hydro/density.hpp"
#include "mote/physics/hydro/eos.hpp"
#include "mote/physics/hydro/force.hpp"
#include "mote/physics/kernels.hpp"
#include "mote/physics/mhd/force.hpp"
#include "mote/physics/mhd/sts.hpp"
#include "mote/physics/step_loops.hpp"

namespace mote {

#ifdef MOTE_USE_FLOAT
std::unique_ptr<Solver> make_device_solver(const SolverConfig&, const ExecutionSpace&) {
  throw std::runtime_error(
      "backend cuda: this is a float build (MOTE_USE_FLOAT=ON), and the device solver is double precision");
}
#else
namespace {

// MOTE_DEVICE_FORCE_RECORDS: unset, "0" or "1" (DeviceSolver::force_records_).
bool force_records_from_env() {
  const char* v = std::getenv("MOTE_DEVICE_FORCE_RECORDS");
  if (!v || !*v || std::string(v) == "0") return false;
  if (std::string(v) == "1") return true;
  throw std::invalid_argument(std::string("environment variable MOTE_DEVICE_FORCE_RECORDS: expected 0 or 1, got '") +
                              v + "'");
}

template <int D>
class DeviceSolver final : public Solver {
 public:
  DeviceSolver(const SolverConfig& cfg, const ExecutionSpace& ex) : ex_(ex), cfg_(cfg) {
    if (device::count() == 0) throw std::runtime_error("backend cuda: no usable device (" + device::why() + ")");
    const Backend hb = backend_enabled(Backend::OpenMP) ? Backend::OpenMP : Backend::Serial;
    host_ = make_solver(cfg, ExecutionSpace::create(hb, 0));
    for (int d = 0; d < D; ++d) {
      box_.lo[d] = static_cast<Real>(cfg.box_lo.at(d));
      box_.hi[d] = static_cast<Real>(cfg.box_hi.at(d));
      box_.periodic[d] = cfg.periodic.at(d);
    }
    if (cfg.dust.two_fluid())
      sigma_drag_ = visit_kernel(cfg.hydro.kernel, [](auto kern) { return Real(double_hump_norm<decltype(kern)>(D)); });
    drag_rate_ = host_->particles().find("dragrate");  // registered by the host solver (implicit drag)
    drag_slope_ = host_->particles().find("dragheat_slope");  // (explicit drag with u)
    force_records_ = force_records_from_env();
  }

  int dim() const override { return D; }
  // The host's copy, brought back; written through the non-const form, it is the state again (the
  // next step uploads it: host_written_).
  ParticleSet& particles() override {
    to_host();
    if (on_device_) host_written_ = true;
    return host_->particles();
  }
  const ParticleSet& particles() const override {
    to_host();
    return std::as_const(*host_).particles();
  }
  const HydroFields& fields() const override { return host_->fields(); }
  const HydroParams& params() const override { return host_->params(); }
  const DustParams& dust() const override { return host_->dust(); }
  const ExternalForces& external() const override { return host_->external(); }
  const MhdParams& mhd() const override { return host_->mhd(); }
  const ExecutionSpace& exec() const override { return ex_; }
  std::vector<double> box_lo() const override { return host_->box_lo(); }
  std::vector<double> box_hi() const override { return host_->box_hi(); }
  std::vector<bool> box_periodic() const override { return host_->box_periodic(); }

  // On the host (the set-up's first evaluation and time step), then every field to the device.
  // Called again after steps, it evaluates the run's current state (brought back first), as on
  // the CPU, and the counts go on from the run's: the host's evaluation adds to them.
  void initialise() override {
    to_host();
    const long long nd = host_->nderivs(), ns = host_->sts_substeps(), nr = host_->nrebuilds();
    const DustValidity v0 = host_->dust_validity();
    sync_host_clock();
    host_->initialise();
    dt_next_ = host_->dt();
    nderivs_ += host_->nderivs() - nd;
    sts_substeps_ += host_->sts_substeps() - ns;
    nrebuilds_ += host_->nrebuilds() - nr;
    npairs_ = host_->neighbour_pairs();
    add_validity(v0, host_->dust_validity());  // the evaluation's time step, counted there
    upload(List::host_built);
  }

  // The first step uploads the host state when initialise() did not (a restart restores a
  // snapshot into particles() and sets the clock, without an evaluation: as on the host), and so
  // does a step after the host's copy was written (particles(), non-const). After a write to the
  // device's own particles (brought back in its order, with its list's build positions and radii,
  // no rebuild due, no particle added or removed), the device keeps its list and skin, as the
  // CPU keeps its own: the list check then decides, over the written positions.
  void step(double dt_max) override {
    if (!on_device_ || host_written_)
      upload(on_device_ && host_in_device_order_ && !rebuild_next_ && host_->particles().size() == n() ? List::keep
                                                                                                        : List::rebuild);
    host_current_ = false;  // from the first kick on (a check within the step must read the device)
    double dt = dt_next_;
    if (dt_max > 0 && dt > dt_max) dt = dt_max;
    const Real hdt = Real(0.5 * dt);
    kick(hdt, false);
    if (!cfg_.fixed_particles) {
      loops::Drift<D> dr;
      for (int d = 0; d < D; ++d) {
        dr.x[d] = dp(F().x, d);
        dr.v[d] = dp(F().v, d);
      }
      dr.h = dp(F().h);
      dr.divv = dp(F().divv);
      dr.box = box_;
      dr.dt = Real(dt);
      launch("step::drift", dr);
    }
    copy_predictor(hdt);
    derivs(dt);
    kick(hdt, true);
    if (cfg_.mhd.enabled && cfg_.mhd.sts && cfg_.mhd.parabolic()) super_time_step(dt);  // operator split
    time_ += dt;
    ++nsteps_;
    accrete();
    dt_next_ = timestep();
    check_dust_validity(dt_next_);
    host_current_ = false;
  }

  // The host's accretion (hydro_solver.cpp, accrete): the particles inside the radius counted on
  // the device; where there are any, their flags and masses come to the host, which orders the
  // survivors (accretion_order, so the same particles go with the same mass sums), and the device
  // keeps the survivors' fields in that order; the next step rebuilds the list.
  void accrete() {
    const ExternalForces& ext = cfg_.external;
    if (!ext.point_mass || !(ext.accretion_radius > 0)) return;
    loops::Accreted<D> acc;
    acc.ext = ext;
    for (int d = 0; d < D; ++d) acc.x[d] = dp(F().x, d);
    acc.out = scratch_.data();
    launch("external::accrete", acc);
    ScopedTimer t(ex_.profiler(), "external::accrete");
    const std::size_t nold = n();
    const double count = device::reduce_sum(scratch_.data(), nold);
    if (count == 0) return;
    if (static_cast<std::size_t>(count) == nold) throw_every_particle_accreted(ext, nold, time_, nsteps_);
    std::vector<double> flag(nold);
    std::vector<Real> m(nold);
    device::to_host(flag.data(), scratch_.data(), nold * sizeof(double));
    device::to_host(m.data(), dp(F().m), nold * sizeof(Real));
    const std::vector<LocalIndex> order =
        accretion_order(nold, [&](std::size_t i) { return flag[i] != 0; }, m.data(), accreted_mass_, naccreted_);
    const std::size_t nnew = nold - static_cast<std::size_t>(count);
    const device::Array<LocalIndex> dorder(order.data(), nnew);
    dev_.permute(dorder.data(), nnew);
    host_current_ = false;
    force_rebuild();
  }

  void force_rebuild() override {
    rebuild_next_ = true;
    skin_ = cfg_.hydro.skin;
    fast_checks_ = 0;
    ngas_ = 0;  // until the rebuild orders the phases again
    if (!on_device_ || host_written_) {
      // a restart (app::restore_snapshot) before the first upload, or a state written on the
      // host: that is the state the device will take, so the host prepares it, with the run's
      // clock (the implicit drag's predictor copy, list, densities and sound speeds; its check of
      // the values)
      sync_host_clock();
      host_->force_rebuild();
      host_in_device_order_ = false;  // (the implicit drag's rebuild there reorders it)
    } else if (implicit_drag()) {
      // as the host: the first kick's drag operator needs the list, densities and sound speeds
      // (and the rebuild reorders the particles: the host's copy is stale)
      copy_predictor(0);
      rebuild();
      density();
      eos();
      host_current_ = false;
    }
  }

  // On the device: the host's terms (collect_diagnostics) reduced over the resident fields, so a
  // log written every step brings none of them back.
  Diagnostics diagnostics() const override {
    if (!on_device_ || host_current_) {
      sync_host_clock();  // (set_time or set_dt since the host's copy was made)
      return host_->diagnostics();
    }
    auto t = diagnostic_terms<D>(
        F(), [&](FieldRef f, int c) { return dp_or_null(f, c); }, types(), cfg_.mhd.enabled, cfg_.external);
    t.out = scratch_.data();
    const DiagnosticScene sc{n(), time_, dt_next_, cfg_.dust.two_fluid(), cfg_.mhd.enabled, double(cfg_.hydro.alpha)};
    return collect_diagnostics<D>(
        t, sc, [&](const loops::DiagnosticTerm<D>& term, DiagnosticOp op) { return reduce("diag::sums", term, op); });
  }
  // On the device, one loop and one reduction over every written component (a loop for each
  // NonFinite::capacity of them); only a non-finite value brings the fields back, for the host's
  // message (particle, field, time).
  void check_finite() const override {
    if (!on_device_ || host_current_) {
      sync_host_clock();
      return host_->check_finite();
    }
    const ParticleSet& ps = host_->particles();
    loops::NonFinite nf;
    nf.out = scratch_.data();
    bool bad = false;
    const auto flush = [&] {
      if (nf.ncomp > 0 && !bad) bad = reduce("step::check_finite", nf, Op::Max) > 0;
      nf.ncomp = 0;
    };
    for (std::size_t k = 0; k < ps.nfields(); ++k) {
      const FieldRef f = ps.handle(static_cast<int>(k));
      const FieldInfo& info = ps.info(f);
      if (!info.output && !info.restart) continue;
      for (int c = 0; c < f.ncomp; ++c) {
        if (nf.ncomp == loops::NonFinite::capacity) flush();
        nf.a[nf.ncomp++] = dp(f, c);
      }
    }
    flush();
    if (bad) {
      to_host();
      host_->check_finite();  // throws NonFiniteError naming the first one
      throw std::logic_error("device check_finite: a non-finite value on the device is not in the host's copy");
    }
  }
  StreamCrossing stream_crossing(double t_run) override {
    // on the host's copy of the state; the host's list is the one of its own evaluation, in its
    // order then: with a rebuild due, its stream_crossing builds the pairs of the current state
    to_host();
    host_->force_rebuild();
    host_in_device_order_ = false;  // (the implicit drag's rebuild there reorders it)
    return host_->stream_crossing(t_run);
  }

 private:
  const HydroFields& F() const { return host_->fields(); }
  std::size_t n() const { return dev_.size(); }
  Real* dp(FieldRef f, int c = 0) const { return dev_.data(f, c); }
  Real* dp_or_null(FieldRef f, int c = 0) const { return f.valid() ? dev_.data(f, c) : nullptr; }

  // What an upload does with the device's list: the next evaluation rebuilds it (a restart, a
  // write on the host that reordered or resized the particles); it stays, with its skin and the
  // scratch arrays (the host's copy is the device's particles in its order, written); or the
  // device takes the list the host's evaluation has just built (initialise).
  enum class List { rebuild, keep, host_built };

  // Every field of the host particle set to the device (into the arrays held with List::keep),
  // with the device's scratch arrays.
  void upload(List list) {
    const ParticleSet& ps = host_->particles();
    if (ps.size() == 0) throw std::runtime_error("solver has no particles");
    sync_host_clock();  // the host's checks name the run's time while its copy is current
    dev_.upload(ps);
    host_current_ = true;
    host_written_ = false;
    host_in_device_order_ = true;
    if (list == List::keep) return;
    const std::size_t n = ps.size();
    scratch_ = device::Array<double>(n);
    status_ = device::Array<std::uint8_t>(n);
    divv_new_ = device::Array<Real>(n);
    if (cfg_.mhd.enabled) {
      alpha_new_ = device::Array<Real>(n);
      rfac_ = device::Array<Real>(n);
      hinv_ = device::Array<Real>(n);
      if (cfg_.mhd.sts && cfg_.mhd.parabolic()) sts_d_ = device::Array<Real>(4 * n);
    }
    skin_ = cfg_.hydro.skin;  // the host's list was built with it: its solver never adapts a skin
    fast_checks_ = 0;
    rebuild_next_ = true;
    on_device_ = true;
    // the implicit drag acts in the first kick, before any search: it takes a list made here
    // (the densities and sound speeds it needs came with the fields)
    if (list == List::host_built && (cfg_.hydro.cache_neighbours || implicit_drag()))
      take_host_list();
    else if (implicit_drag())
      rebuild();
  }

  // The list of the host's evaluation, made again on the device: the same build (every pair
  // within rlist at the build positions xbuild, both uploaded with the fields), on the host's
  // Morton order. Not a rebuild of the run's: the host counted it, and the first step's list check
  // decides over it, as the CPU's first step decides over its own.
  void take_host_list() {
    const Real* xb[D];
    for (int d = 0; d < D; ++d) xb[d] = dp(F().xbuild, d);
    steps_on_list_ = 0;
    list_.build(xb, dp(F().rlist), n(), box_, ex_.profiler());
    npairs_ = list_.total();
    count_gas();
    rebuild_next_ = false;
  }
  void count_gas() {
    ngas_ = 0;
    if (types()) {
      launch("neigh::reorder", loops::GasFlag{types(), scratch_.data()});
      ngas_ = static_cast<LocalIndex>(device::reduce_sum(scratch_.data(), n()));
    }
  }

  template <class Fn>
  void launch(const char* label, const Fn& fn) const {
    ScopedTimer t(ex_.profiler(), label);
    device::parallel_for(n(), fn);
  }
  // fn writes one value a particle into scratch_, reduced here by op
  using Op = DiagnosticOp;
  template <class Fn>
  double reduce(const char* label, const Fn& fn, Op op) const {
    ScopedTimer t(ex_.profiler(), label);
    device::parallel_for(n(), fn);
    return op == Op::Sum   ? device::reduce_sum(scratch_.data(), n())
           : op == Op::Min ? device::reduce_min(scratch_.data(), n())
                           : device::reduce_max(scratch_.data(), n());
  }

  // The device fields back into the host particle set (and the host solver's clock), when stale.
  void to_host() const {
    if (!on_device_ || host_current_) return;
    ParticleSet& ps = host_->particles();
    if (ps.size() != dev_.size()) ps.resize(dev_.size());  // accreted on the device
    dev_.download(ps);
    sync_host_clock();
    host_current_ = true;
    host_in_device_order_ = true;
  }
  void sync_host_clock() const {
    host_->set_time(time_);
    host_->set_dt(dt_next_);
    host_->set_nsteps(nsteps_);
  }

  void axpy(const char* label, FieldRef y, FieldRef dy, int c, Real k) { launch(label, loops::Axpy{dp(y, c), dp(dy, c), k}); }

  // The host's kick: the one that opens a step (closing = false) or closes it.
  void kick(Real hdt, bool closing) {
    const bool fixed = cfg_.fixed_particles;
    if (!fixed) {
      for (int d = 0; d < D; ++d) axpy("step::kick", F().v, F().a, d, hdt);
      if (implicit_drag()) drag_operator(hdt);
      if (drag_slope_.valid() && closing) drag_work();
    }
    if (F().u.valid()) axpy("step::kick", F().u, F().dudt, 0, hdt);
    if (drag_slope_.valid()) axpy("step::kick", F().u, drag_slope_, 0, (closing ? -hdt : hdt) * hdt / 2);
    if (cfg_.mhd.enabled) {
      for (int c = 0; c < 3; ++c) axpy("mhd::kick", F().B, F().dB, c, hdt);
      axpy("mhd::kick", F().psi, F().dpsi, 0, hdt);
      if (!fixed)
        for (int c = 0; c < 3 - D; ++c) axpy("mhd::kick", F().vout, F().aout, c, hdt);
    }
    if (F().ddustevol.valid()) axpy("dust::kick", F().dustevol, F().ddustevol, 0, hdt);
    if (F().deltav.valid())
      for (int d = 0; d < D; ++d)
        launch("dust::deltav", loops::DecayDeltav{dp(F().deltav, d), dp(F().deltav, d), dp(F().ddeltav, d), dp(F().tstop), hdt});
  }

  void predict(const char* label, FieldRef out, FieldRef y, FieldRef dy, int c, bool move, Real hdt) {
    launch(label, loops::Predict{dp(out, c), dp(y, c), move && dy.valid() ? dp(dy, c) : nullptr, hdt});
  }

  void copy_predictor(Real hdt) {
    const bool fixed = cfg_.fixed_particles;
    for (int d = 0; d < D; ++d) predict("step::predict", F().vpred, F().v, F().a, d, !fixed, hdt);
    if (F().u.valid()) predict("step::predict", F().upred, F().u, F().dudt, 0, true, hdt);
    if (cfg_.mhd.enabled) {
      for (int c = 0; c < 3; ++c) predict("mhd::predict", F().Bpred, F().B, F().dB, c, true, hdt);
      predict("mhd::predict", F().psipred, F().psi, F().dpsi, 0, true, hdt);
      for (int c = 0; c < 3 - D; ++c) predict("mhd::predict", F().voutpred, F().vout, F().aout, c, !fixed, hdt);
    }
    if (F().dustpred.valid()) predict("dust::predict", F().dustpred, F().dustevol, F().ddustevol, 0, true, hdt);
    if (F().deltav.valid())
      for (int d = 0; d < D; ++d)
        launch("dust::deltav",
               loops::DecayDeltav{dp(F().deltavpred, d), dp(F().deltav, d), dp(F().ddeltav, d), dp(F().tstop), hdt});
  }

  // The host's rule (hydro_solver.cpp, list_valid; step_loops.hpp, RelativeListSlack): the list
  // stays complete while R h_a + |dx_a - dx_b| <= rlist_a for every b that can be in range now.
  bool list_valid() {
    if (rebuild_next_ || !cfg_.hydro.cache_neighbours) return false;
    loops::Displacement<D> disp;
    for (int d = 0; d < D; ++d) {
      disp.x[d] = dp(F().x, d);
      disp.xb[d] = dp(F().xbuild, d);
    }
    disp.box = box_;
    disp.out = scratch_.data();
    const Real R = kernel_radius(cfg_.hydro.kernel);
    ++steps_on_list_;
    const Real maxabs = Real(reduce("neigh::check", disp, Op::Max));
    if (!(maxabs <= loops::kRealBig)) return false;  // a NaN or infinite position: the rebuild names it
    const loops::AbsoluteListSlack<D> ab{disp, dp(F().h), dp(F().rlist), R, maxabs, scratch_.data(), dp(F().rvalid)};
    if (reduce("neigh::check", ab, Op::Max) <= 0) return true;
    if (!probe_relative(skin_, cfg_.hydro.skin, fast_checks_)) return false;

    Real u[D];
    for (int d = 0; d < D; ++d) {  // the reference displacement: the centre of their bounding box
      disp.component = d;
      const Real lo = Real(reduce("neigh::check", disp, Op::Min));
      const Real hi = Real(reduce("neigh::check", disp, Op::Max));
      u[d] = Real(0.5) * (lo + hi);
    }
    disp.component = -1;
    for (int d = 0; d < D; ++d) disp.u[d] = u[d];
    const Real maxdisp = Real(reduce("neigh::check", disp, Op::Max));
    const Real rlmin = Real(reduce("neigh::check", loops::Value{dp(F().rlist), scratch_.data()}, Op::Min));

    const CellGrid<D>& g = list_.grid();
    const std::size_t nc = g.ncells();
    if (cell_box_[0].size() != nc)
      for (auto& a : cell_box_) a = device::Array<Real>(nc);
    loops::CellDisplacementBox<D, std::uint64_t> cb;
    loops::RelativeListSlack<D> sl;
    for (int d = 0; d < D; ++d) {
      cb.x[d] = sl.x[d] = disp.x[d];
      cb.xb[d] = sl.xb[d] = disp.xb[d];
      cb.lo[d] = cell_box_[d].data();
      cb.hi[d] = cell_box_[D + d].data();
      sl.u[d] = u[d];
    }
    cb.box = sl.box = box_;
    cb.start = list_.cell_starts();
    cb.parts = list_.cell_particles();
    loops::window_widths(g, rlmin + 2 * maxdisp, sl.width);
    {
      ScopedTimer t(ex_.profiler(), "neigh::check");
      device::parallel_for(nc, cb);
      loops::unite_blocks(g, cell_box_, sl, [&](const loops::CellWindowUnion<D>& wu) { device::parallel_for(nc, wu); });
    }
    sl.grid = g;
    sl.h = dp(F().h);
    sl.rlist = dp(F().rlist);
    sl.R = R;
    sl.maxdisp = maxdisp;
    sl.r = 2 * maxdisp;
    sl.out = scratch_.data();
    sl.valid = dp(F().rvalid);
    const double worst = reduce("neigh::check", sl, Op::Max);
    if (worst > 0) {
      const double q =
          reduce("neigh::check", loops::ListApproach{dp(F().rlist), dp(F().rvalid), dp(F().h), R, scratch_.data()},
                 Op::Max);
      skin_ = next_skin(Real(q / double(steps_on_list_)), cfg_.hydro.skin);
    }
    return worst <= 0;
  }

  void rebuild() {
    // as the host's rebuild: a NaN position or h would otherwise surface as a neighbour-search
    // error (check_finite reduces on the device and brings the fields back only to name the value)
    check_finite();
    host_in_device_order_ = false;  // the device's particles are reordered (the host's copy, until brought back)
    const Real R = kernel_radius(cfg_.hydro.kernel);
    const Real fac = R * (1 + (cfg_.hydro.cache_neighbours ? skin_ : Real(0)));
    steps_on_list_ = 0;
    launch("neigh::radius", loops::ListRadius{dp(F().h), dp(F().rlist), fac});
    const Real* x[D];
    for (int d = 0; d < D; ++d) x[d] = dp(F().x, d);
    typename device::NeighbourList<D>::Grid grid;  // the same for the permuted particles: the list takes it
    {
      ScopedTimer t(ex_.profiler(), "neigh::reorder");
      grid.cells = device::NeighbourList<D>::make_grid(x, dp(F().rlist), n(), box_, &grid.rmax);
      // two-fluid: gas before dust, so each sorted list holds one phase after the other
      const device::Array<LocalIndex> order = device::morton_order<D>(x, n(), grid.cells, types());
      dev_.permute(order.data());
    }
    for (int d = 0; d < D; ++d) x[d] = dp(F().x, d);
    list_.build(x, dp(F().rlist), n(), box_, ex_.profiler(), &grid);  // timed part by part
    for (int d = 0; d < D; ++d) launch("neigh::radius", loops::Copy{dp(F().xbuild, d), dp(F().x, d)});
    launch("neigh::radius", loops::Copy{dp(F().rvalid), dp(F().rlist)});
    npairs_ = list_.total();
    count_gas();
    ++nrebuilds_;
    rebuild_next_ = false;
  }

  template <class Fn>
  void pair_inputs(Fn& fn) {
    fn.m = dp(F().m);
    fn.h = dp(F().h);
    fn.rho = dp(F().rho);
    fn.omega = dp(F().omega);
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.type = types();
    fn.ngas = ngas_;
  }

  // Calls f(K{}) with the scene's kernel as a type: the device loops are instantiated for every
  // kernel (physics/cuda/loops*.cu).
  template <class Fn>
  void with_kernel(Fn&& f) {
    visit_kernel(cfg_.hydro.kernel, f);
  }

  // One density and h pass (DensityFunctor) over the cached list; the status is reduced by density().
  template <class Kern>
  void density_pass() {
    DensityFunctor<D, Kern> fn;
    for (int d = 0; d < D; ++d) fn.x[d] = dp(F().x, d);
    fn.m = dp(F().m);
    fn.rlist = dp(F().rvalid);
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.hfact = cfg_.hydro.hfact;
    fn.tol = cfg_.hydro.tol_h;
    fn.maxit = cfg_.hydro.max_h_iterations;
    fn.h = dp(F().h);
    fn.rho = dp(F().rho);
    fn.omega = dp(F().omega);
    fn.status = status_.data();
    fn.type = types();
    fn.ngas = ngas_;
    launch("hydro::density", fn);
  }

  void density() {
    for (int attempt = 0;; ++attempt) {
      with_kernel([&](auto kern) { density_pass<decltype(kern)>(); });
      const double worst = reduce("hydro::density", loops::StatusValue{status_.data(), scratch_.data()}, Op::Max);
      if (worst == 0) return;
      if (worst == 2 || attempt > 20) {
        to_host_fields();
        const std::vector<std::uint8_t> st = status_.host();
        std::size_t i = 0;
        while (i < st.size() && st[i] != (worst == 2 ? 2 : 1)) ++i;
        const ParticleSet& ps = host_->particles();
        std::ostringstream os;
        if (worst == 2)
          os << "smoothing length of particle " << ps.id[i] << " did not converge in " << cfg_.hydro.max_h_iterations
             << " iterations at t = " << time_ << " (h = " << ps.data(F().h)[i] << ")";
        else
          os << "neighbour list rebuilt 20 times within one density pass at t = " << time_ << ": smoothing length of particle "
             << ps.id[i] << " keeps growing (h = " << ps.data(F().h)[i] << ")";
        throw NonFiniteError(os.str());
      }
      rebuild();  // some h outgrew the cached list
    }
  }
  void to_host_fields() {
    host_current_ = false;
    to_host();
  }

  // The host's check_dust_fraction: two device reductions a step; the fields come back only
  // where eps has left [0, 1], to name the first such particle.
  void check_dust_fraction() {
    ScopedTimer t(ex_.profiler(), "dust::check");
    const double lo = device::reduce_min(dp(F().eps), n()), hi = device::reduce_max(dp(F().eps), n());
    if (!(lo < 0 || hi > 1)) return;
    to_host_fields();
    throw_dust_fraction_outside(host_->particles(), F(), D, time_, nsteps_);
  }

  void eos() {
    const HydroParams& p = cfg_.hydro;
    EosFunctor fn{p.eos, p.gamma, p.cs0, p.q_cs, p.r0, D,
                  dp(F().rho), dp_or_null(F().upred), dp(F().x, 0), D > 1 ? dp(F().x, 1) : nullptr,
                  dp(F().P), dp(F().cs)};
    fn.eps = dp_or_null(F().eps);
    fn.type = types();
    launch("hydro::eos", fn);
  }

  void derivs(double dt) {
    ++nderivs_;
    if (!list_valid()) rebuild();
    density();
    const bool sw = F().alpha.valid();
    if (sw) with_kernel([&](auto kern) {
      VelocityDerivsFunctor<D, decltype(kern)> fn;
      for (int d = 0; d < D; ++d) {
        fn.x[d] = dp(F().x, d);
        fn.v[d] = dp(F().vpred, d);
      }
      pair_inputs(fn);
      fn.divv = divv_new_.data();
      fn.curlv = dp_or_null(F().curlv);
      launch("hydro::divv", fn);
    });
    if (cfg_.dust.one_fluid()) {
      const bool sq = cfg_.dust.diffuses() && cfg_.dust.sqrt_rho_eps;
      launch("dust::state", loops::DustFraction{dp(F().dustpred), dp(F().rho), dp(F().eps), sq});
      if (cfg_.dust.full_one_fluid()) check_dust_fraction();
    }
    eos();
    if (cfg_.mhd.enabled) {
      loops::FastSpeed fs{dp(F().cs), dp(F().rho), {dp(F().Bpred, 0), dp(F().Bpred, 1), dp(F().Bpred, 2)}, dp(F().cfast)};
      launch("mhd::fast", fs);
      ScopedTimer t(ex_.profiler(), "mhd::fast");
      ch_ = Real(cfg_.mhd.overclean * device::reduce_max(dp(F().cfast), n()));
    }
    if (cfg_.dust.one_fluid()) {
      loops::StoppingTime<D> st;
      st.dust = cfg_.dust;
      st.eps = dp(F().eps);
      st.rho = dp(F().rho);
      st.cs = dp(F().cs);
      for (int d = 0; d < D; ++d) st.dv[d] = F().deltavpred.valid() ? dp(F().deltavpred, d) : nullptr;
      st.ts = dp(F().tstop);
      launch("dust::tstop", st);
    }
    if (sw) {
      const HydroParams& p = cfg_.hydro;
      loops::ViscositySwitchUpdate up{p.visc_switch, p.sigma_decay, p.alpha_min, p.alpha_max, dp(F().alpha), dp(F().h),
                                      dp(F().cs), dp(F().divv), divv_new_.data(), dp_or_null(F().curlv), Real(dt)};
      launch("hydro::switch", up);
      launch("hydro::divv", loops::Copy{dp(F().divv), divv_new_.data()});
    }
    force();
  }

  template <DustTerms Dust>
  void force_loop() {
    with_kernel([&](auto kern) { force_loop<Dust, decltype(kern)>(); });
  }
  template <DustTerms Dust, class Kern>
  void force_loop() {
    HydroForceFunctor<D, Kern, Dust> fn;
    const HydroParams& p = cfg_.hydro;
    for (int d = 0; d < D; ++d) {
      fn.x[d] = dp(F().x, d);
      fn.v[d] = dp(F().vpred, d);
      fn.acc[d] = dp(F().a, d);
    }
    fn.m = dp(F().m);
    fn.h = dp(F().h);
    fn.rho = dp(F().rho);
    fn.omega = dp(F().omega);
    fn.P = dp(F().P);
    fn.cs = cfg_.mhd.enabled ? dp(F().cfast) : dp(F().cs);
    fn.u = dp_or_null(F().upred);
    fn.alpha = dp_or_null(F().alpha);
    fn.alpha_const = p.alpha;
    fn.beta = p.beta;
    fn.alpha_u = F().u.valid() ? p.alpha_u : Real(0);
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.dudt = dp_or_null(F().dudt);
    fn.vsigmax = dp(F().vsig);
    fn.divv_out = F().alpha.valid() ? nullptr : dp(F().divv);
    fn.type = types();
    fn.ngas = ngas_;
    if constexpr (Dust != DustTerms::None) {
      fn.eps = dp(F().eps);
      fn.tstop = dp(F().tstop);
      fn.sdust = dp(F().dustpred);
      fn.divv = dp(F().divv);
      fn.ddust = dp_or_null(F().ddustevol);
      if (F().deltav.valid())
        for (int d = 0; d < D; ++d) {
          fn.dv[d] = dp(F().deltavpred, d);
          fn.ddv[d] = dp(F().ddeltav, d);
        }
    }
    const char* label = Dust == DustTerms::None ? "hydro::force" : "hydro+dust::force";
    if constexpr (Dust != DustTerms::Full) {
      if (force_records_) {  // the record path (MOTE_DEVICE_FORCE_RECORDS=1), packed afresh each evaluation
        const std::size_t need = n() * fn.stride;
        if (force_rec_.size() < need) force_rec_ = device::Array<Real>(need);
        launch("hydro::pack", PackRecords<decltype(fn)>{fn, force_rec_.data()});
        fn.rec = force_rec_.data();
        launch(label, ForceFromRecords<decltype(fn)>{fn});
        return;
      }
    }
    launch(label, fn);
  }

  void mhd_loop() {
    with_kernel([&](auto kern) { mhd_pass<decltype(kern)>(); });
    // the switch of the next evaluation (read by every pair of this one, so written after it)
    launch("mhd::force", loops::Copy{dp(F().alphaB), alpha_new_.data()});
    // non-ideal terms from J = curl B, which the MHD loop has just written (as the host: Hall
    // always, Ohmic and ambipolar here unless they are super-time-stepped)
    if (cfg_.mhd.nonideal()) {
      nonideal_coefficients(F().Bpred);
      Real* dB[3] = {dp(F().dB, 0), dp(F().dB, 1), dp(F().dB, 2)};
      nonideal_rates(F().Bpred, !cfg_.mhd.sts, true, dB, dp_or_null(F().dudt), false);
    }
  }
  template <class Kern>
  void mhd_pass() {
    MhdForceFunctor<D, Kern> fn;
    for (int d = 0; d < D; ++d) fn.x[d] = dp(F().x, d);
    for (int i = 0; i < 3; ++i) {
      fn.v[i] = i < D ? dp(F().vpred, i) : dp(F().voutpred, i - D);
      fn.acc[i] = i < D ? dp(F().a, i) : dp(F().aout, i - D);
      fn.B[i] = dp(F().Bpred, i);
      fn.dB[i] = dp(F().dB, i);
      fn.curlB[i] = dp(F().curlB, i);
    }
    fn.psi = dp(F().psipred);
    pair_inputs(fn);
    fn.cfast = dp(F().cfast);
    fn.divv = dp(F().divv);
    fn.alpha_in = cfg_.mhd.resistivity == Resistivity::Switch ? dp(F().alphaB) : nullptr;
    fn.rfac = rfac_.data();
    fn.hinv = hinv_.data();
    fn.ch = ch_;
    fn.p = cfg_.mhd;
    fn.dpsi = dp(F().dpsi);
    fn.divB = dp(F().divB);
    fn.alpha_out = alpha_new_.data();
    fn.dudt = dp_or_null(F().dudt);
    fn.eps = dp_or_null(F().eps);
    if (cfg_.dust.full_one_fluid()) {
      for (int d = 0; d < D; ++d) {
        fn.deltav[d] = dp(F().deltavpred, d);
        fn.ddeltav[d] = dp(F().ddeltav, d);
      }
    }
    launch("mhd::force", fn);
  }

  void nonideal_coefficients(FieldRef Bf) {
    launch("mhd::eta", loops::NonIdealCoefficients{cfg_.mhd,
                                                   {dp(Bf, 0), dp(Bf, 1), dp(Bf, 2)},
                                                   dp(F().rho),
                                                   {dp(F().etaO), dp(F().etaH), dp(F().etaA)}});
  }
  // The inputs the pair loops over J = curl B share (CurlBFunctor, NonIdealFunctor): positions,
  // the field Bf, J, and the list.
  template <class Fn>
  void current_inputs(Fn& fn, FieldRef Bf) {
    for (int d = 0; d < D; ++d) fn.x[d] = dp(F().x, d);
    for (int i = 0; i < 3; ++i) {
      fn.B[i] = dp(Bf, i);
      fn.J[i] = dp(F().curlB, i);
    }
    pair_inputs(fn);
  }
  void nonideal_rates(FieldRef Bf, bool ohm_ad, bool hall, Real* const dB[3], Real* dudt, bool assign) {
    with_kernel([&](auto kern) {
      NonIdealFunctor<D, decltype(kern)> fn;
      current_inputs(fn, Bf);
      for (int i = 0; i < 3; ++i) fn.dB[i] = dB[i];
      fn.eta[0] = dp(F().etaO);
      fn.eta[1] = dp(F().etaH);
      fn.eta[2] = dp(F().etaA);
      fn.ohm_ad = ohm_ad;
      fn.hall = hall;
      fn.dudt = dudt;
      fn.assign = assign;
      fn.eps = dp_or_null(F().eps);
      launch("mhd::nonideal", fn);
    });
  }
  // J = curl B of the field Bf (the super-time-stepping substeps; a full evaluation's MHD loop writes it)
  void current_density(FieldRef Bf) {
    with_kernel([&](auto kern) {
      CurlBFunctor<D, decltype(kern)> fn;
      current_inputs(fn, Bf);
      launch("mhd::current", fn);
    });
  }
  loops::NonIdealStep nonideal_step(bool hall, bool parabolic) const {
    return {dp(F().h), {dp(F().etaO), dp(F().etaH), dp(F().etaA)}, double(cfg_.mhd.c_nonideal), hall, parabolic,
            scratch_.data()};
  }

  // Super-time-stepping of the Ohmic and ambipolar terms over dt, substep for substep the host's
  // (hydro_solver.cpp, super_time_step): the substep count and lengths from the explicit
  // parabolic step, then per substep eta, J and -curl E of the current field at fixed positions.
  void super_time_step(double dt) {
    nonideal_coefficients(F().B);
    const StsSchedule sts =
        sts_schedule(dt, reduce("mhd::timestep", nonideal_step(false, true), Op::Min), cfg_.mhd.sts_nu);
    Real* dB[3] = {sts_d_.data(), sts_d_.data() + n(), sts_d_.data() + 2 * n()};
    Real* du = F().u.valid() ? sts_d_.data() + 3 * n() : nullptr;
    for (int j = 1; j <= sts.N; ++j) {
      const double tau = sts.tau(j);
      if (j > 1) nonideal_coefficients(F().B);
      current_density(F().B);
      nonideal_rates(F().B, true, false, dB, du, true);
      const Real t = Real(tau);
      for (int c = 0; c < 3; ++c) launch("mhd::sts", loops::Axpy{dp(F().B, c), dB[c], t});
      if (du) launch("mhd::sts", loops::Axpy{dp(F().u), du, t});
      ++sts_substeps_;
    }
  }

  // Two-fluid dust: the particle types (gas 1, dust 7), or null.
  const std::int8_t* types() const { return cfg_.dust.two_fluid() ? dev_.itype() : nullptr; }
  bool implicit_drag() const { return cfg_.dust.two_fluid() && cfg_.dust.implicit_drag; }

  // The inputs both two-fluid drag functors share, with velocities v (hydro_solver.cpp, fill_drag_inputs).
  template <class Fn>
  void drag_inputs(Fn& fn, FieldRef v) {
    for (int d = 0; d < D; ++d) {
      fn.x[d] = dp(F().x, d);
      fn.v[d] = dp(v, d);
    }
    fn.m = dp(F().m);
    fn.h = dp(F().h);
    fn.rho = dp(F().rho);
    fn.cs = dp(F().cs);
    fn.type = types();
    fn.ngas = ngas_;
    fn.off = list_.offsets();
    fn.nbr = list_.indices();
    fn.box = box_;
    fn.dust = cfg_.dust;
    fn.sigma_d = sigma_drag_;
    fn.tsmin = dp(F().tstop);
  }
  // Explicit two-fluid drag between gas and dust particles, added to the accelerations (its heating
  // rate at v* into du/dt only where drag_work does not heat: dust.drag_heating = rate, fixed particles).
  void drag_loop() {
    with_kernel([&](auto kern) {
      TwoFluidDragFunctor<D, decltype(kern)> fn;
      drag_inputs(fn, F().vpred);
      for (int d = 0; d < D; ++d) fn.acc[d] = dp(F().a, d);
      fn.dudt = drag_slope_.valid() ? nullptr : dp_or_null(F().dudt);
      launch("dust::drag", fn);
    });
  }
  // The explicit drag's heating over the kicks around the force evaluation (the host's drag_work).
  void drag_work() {
    with_kernel([&](auto kern) {
      TwoFluidDragFunctor<D, decltype(kern)> fn;
      drag_inputs(fn, F().vpred);
      for (int d = 0; d < D; ++d) {
        fn.acc[d] = dp(F().a, d);
        fn.v1[d] = dp(F().v, d);
      }
      fn.dudt = dp(F().dudt);
      fn.work = true;
      fn.q1 = dp(drag_slope_);
      launch("dust::drag_heat", fn);
    });
  }
  // Implicit two-fluid drag over tau (the host's implicit_drag): rates, the new velocities into
  // vpred (free during a kick), the heating from v and vpred, then vpred copied back into v.
  void drag_operator(Real tau) {
    with_kernel([&](auto kern) {
      ImplicitDragFunctor<D, decltype(kern)> fn;
      drag_inputs(fn, F().v);
      for (int d = 0; d < D; ++d) fn.vnew[d] = dp(F().vpred, d);
      fn.tau = tau;
      fn.rate = dp(drag_rate_);
      fn.u = dp_or_null(F().u);
      using Fn = decltype(fn);
      for (auto pass : {Fn::Rate, Fn::Update, Fn::Heat}) {
        if (pass == Fn::Heat && !fn.u) break;  // an isothermal gas has no heating
        fn.pass = pass;
        launch(pass == Fn::Heat ? "dust::drag_heat" : "dust::drag_implicit", fn);
      }
    });
    for (int d = 0; d < D; ++d) launch("dust::drag_implicit", loops::Copy{dp(F().v, d), dp(F().vpred, d)});
  }

  void force() {
    if (cfg_.mhd.enabled) launch("mhd::factors", loops::MhdFactors{dp(F().h), dp(F().rho), dp(F().omega), rfac_.data(), hinv_.data()});
    switch (cfg_.dust.method) {
      case DustMethod::OneFluid: force_loop<DustTerms::Full>(); break;
      case DustMethod::HeavyFluid: force_loop<DustTerms::HeavyFluid>(); break;
      case DustMethod::TerminalVelocity:
        if (cfg_.dust.sqrt_rho_eps) force_loop<DustTerms::DiffuseSqrt>();
        else force_loop<DustTerms::DiffuseEps>();
        break;
      case DustMethod::TwoFluid:
        force_loop<DustTerms::None>();
        if (!cfg_.dust.implicit_drag) drag_loop();  // implicit: applied in the kicks instead
        break;
      default: force_loop<DustTerms::None>(); break;
    }
    if (cfg_.mhd.enabled) mhd_loop();
    if (cfg_.external.any()) {
      loops::ExternalForce<D> ef;
      ef.ext = cfg_.external;
      for (int d = 0; d < D; ++d) {
        ef.x[d] = dp(F().x, d);
        ef.a[d] = dp(F().a, d);
      }
      launch("external::force", ef);
    }
  }

  double timestep() {
    loops::StepLimit<D> sl;
    sl.h = dp(F().h);
    sl.vsig = dp(F().vsig);
    for (int d = 0; d < D; ++d) sl.a[d] = dp(F().a, d);
    sl.c_cour = cfg_.hydro.c_cour;
    sl.c_force = cfg_.hydro.c_force;
    sl.ch = cfg_.mhd.enabled && cfg_.mhd.cleaning ? double(ch_) : 0.0;
    sl.fixed = cfg_.fixed_particles;
    sl.out = scratch_.data();
    double dt = reduce("step::timestep", sl, Op::Min);
    if (cfg_.dust.two_fluid() && !cfg_.dust.implicit_drag) {
      const double tsmin =
          reduce("dust::timestep", loops::StoppingTimeOverStep{dp(F().tstop), 0, false, scratch_.data()}, Op::Min);
      dt = std::min(dt, double(cfg_.dust.c_drag) * tsmin);
    }
    if (cfg_.mhd.enabled && cfg_.mhd.nonideal()) {  // Hall always; Ohmic and ambipolar unless super-time-stepped
      // eta of the last evaluation
      dt = std::min(dt, reduce("mhd::timestep", nonideal_step(true, !cfg_.mhd.sts), Op::Min));
    }
    if (cfg_.dust.diffuses()) {  // as the host (hydro_solver.cpp, timestep_raw)
      const loops::DiffusionStep ds{dp(F().h), dp(F().eps), dp(F().tstop), dp(F().cs), double(cfg_.dust.c_diff),
                                    scratch_.data()};
      const double dtd = reduce("dust::timestep", ds, Op::Min);
      if (dtd < dt) ++validity_.steps_diffusion_limited;
      dt = std::min(dt, dtd);
    }
    if (!(dt > 0) || !std::isfinite(dt)) {
      std::ostringstream os;
      os << "time step collapsed to " << dt << " at t = " << time_ << " (step " << nsteps_ << ", device)";
      throw NonFiniteError(os.str());
    }
    return dt;
  }

  // The host's counts from before to after an evaluation there, added to the run's.
  void add_validity(const DustValidity& before, const DustValidity& after) {
    validity_.max_ts_over_dt = std::max(validity_.max_ts_over_dt, after.max_ts_over_dt);
    validity_.steps_diffusion_limited += after.steps_diffusion_limited - before.steps_diffusion_limited;
    if (after.steps_ts_above_dt > before.steps_ts_above_dt) {
      validity_.steps_ts_above_dt += after.steps_ts_above_dt - before.steps_ts_above_dt;
      validity_.particles_ts_above_dt = after.particles_ts_above_dt;
      if (validity_.time_first_violation < 0) validity_.time_first_violation = after.time_first_violation;
    }
  }

  // Where the terminal-velocity approximation is used with t_s above the step (as the host's
  // check_dust_validity): the largest t_s / dt, and the steps and particles where t_s > dt.
  void check_dust_validity(double dt) {
    if (!cfg_.dust.diffuses()) return;
    const double tsmax =
        reduce("dust::validity", loops::StoppingTimeOverStep{dp(F().tstop), dt, false, scratch_.data()}, Op::Max);
    validity_.max_ts_over_dt = std::max(validity_.max_ts_over_dt, tsmax / dt);
    if (tsmax > dt) {
      ++validity_.steps_ts_above_dt;
      device::parallel_for(n(), loops::StoppingTimeOverStep{dp(F().tstop), dt, true, scratch_.data()});
      validity_.particles_ts_above_dt = static_cast<long long>(device::reduce_sum(scratch_.data(), n()));
      if (validity_.time_first_violation < 0) validity_.time_first_violation = time_;
    }
  }

  ExecutionSpace ex_;
  SolverConfig cfg_;
  std::unique_ptr<Solver> host_;
  Box<D> box_;
  mutable device::ParticleFields dev_;
  device::NeighbourList<D> list_;
  mutable device::Array<double> scratch_;  // per-particle values to reduce
  device::Array<Real> cell_box_[4 * D];    // the list check's displacement boxes per cell (lo, hi; two sets)
  device::Array<std::uint8_t> status_;
  device::Array<Real> divv_new_, alpha_new_, rfac_, hinv_;
  // The hydro force loop of every form but the full one fluid from packed neighbour records
  // (HydroForceFunctor::record_pairs) rather than from the field arrays: MOTE_DEVICE_FORCE_RECORDS
  // = 1 or 0 (the default), so that a GPU check can time both in one run.
  bool force_records_ = false;
  device::Array<Real> force_rec_;
  device::Array<Real> sts_d_;  // super-time-stepping: the substep's dB (3 n) and du/dt (n)
  Real ch_ = 0;
  Real sigma_drag_ = 0;  // two-fluid: the double-hump normalisation
  FieldRef drag_rate_;   // implicit two-fluid drag: the relaxation rate per particle
  FieldRef drag_slope_;  // explicit two-fluid drag with u: the heating's change along a kick
  LocalIndex ngas_ = 0;  // two-fluid: particles [0, ngas_) are gas after each rebuild (0: no phases)
  Real skin_ = Real(0.1);
  long long steps_on_list_ = 0;
  long long fast_checks_ = 0;  // probe_relative
  bool rebuild_next_ = true;
  bool on_device_ = false;            // initialise() has uploaded the fields
  mutable bool host_current_ = true;  // the host particle set holds the device state
  bool host_written_ = false;         // ... and was written since (particles()): the next step uploads it
  // the host's copy holds the device's particles in the device's order, with the fields of the
  // device's list (xbuild, rlist): false from a reordering on either side (a rebuild on the
  // device; the host's force_rebuild, in force_rebuild and stream_crossing) until brought back
  mutable bool host_in_device_order_ = false;
};

}  // namespace

std::unique_ptr<Solver> make_device_solver(const SolverConfig& config, const ExecutionSpace& ex) {
  switch (config.hydro.dim) {
    case 1: return std::make_unique<DeviceSolver<1>>(config, ex);
    case 2: return std::make_unique<DeviceSolver<2>>(config, ex);
    case 3: return std::make_unique<DeviceSolver<3>>(config, ex);
  }
  throw std::invalid_argument("dimension must be 1, 2 or 3");
}
#endif  // MOTE_USE_FLOAT

}  // namespace mote
