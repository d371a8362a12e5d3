// Solver <-> io::Snapshot (see snapshot_io.hpp).
#include "mote/app/snapshot_io.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace mote::app {

namespace {
constexpr int ntypes = 8;  // Phantom's maxtypes in a standard build is larger; 8 covers gas..dust
}

std::string evolved_dust_variable(const DustParams& dp) {
  return dp.diffuses() && dp.sqrt_rho_eps ? "sqrt_rho_eps" : "eps";
}

SnapshotDust snapshot_dust(const io::Snapshot& snap) {
  SnapshotDust d;
  auto get = [&](const char* key) {
    const auto it = snap.header_string.find(key);
    return it == snap.header_string.end() ? std::string() : it->second;
  };
  d.method = get("dust_method");
  if (d.method.empty()) d.method = "none";
  d.variable = get("dust_variable");
  if (d.variable.empty() && (d.method == "one_fluid" || d.method == "heavy")) d.variable = "eps";
  d.drag_integration = get("dust_drag_integration");
  return d;
}

io::Snapshot make_snapshot(const Solver& solver, const std::string& scene_toml) {
  const ParticleSet& ps = solver.particles();
  const HydroFields& f = solver.fields();
  const HydroParams& p = solver.params();
  const std::size_t n = ps.size();
  const int D = solver.dim();
  io::Snapshot snap;
  snap.header_string["fileident"] = "FT:Phantom Mote SPH snapshot";
  snap.header_string["mote_scene"] = scene_toml;
  snap.header_real["time"] = solver.time();
  snap.header_real["dtnext"] = solver.dt();
  snap.header_real["gamma"] = p.eos == Eos::Adiabatic ? p.gamma : 1.0;
  snap.header_real["hfact"] = p.hfact;
  snap.header_real["polyk"] = p.eos == Eos::Adiabatic ? 0.0 : p.cs0 * p.cs0;
  snap.header_real["udist"] = 1.0;
  snap.header_real["umass"] = 1.0;
  snap.header_real["utime"] = 1.0;
  snap.header_real["umagfd"] = 1.0;
  snap.header_int["nparttot"] = static_cast<long long>(n);
  snap.header_int["ntypes"] = ntypes;
  snap.header_int["ndim"] = D;
  snap.header_int["nstep"] = solver.nsteps();
  snap.header_int["isink"] = 0;
  snap.header_int["ieos"] = p.eos == Eos::Adiabatic ? 2 : (p.eos == Eos::Isothermal ? 1 : 3);
  if (solver.mhd().enabled) {
    // SPMHD parameters under Phantom's header names (B in units with mu_0 = 1: umagfd = 1)
    const MhdParams& mp = solver.mhd();
    snap.header_real["alphaB"] = mp.alpha_B;
    snap.header_real["psidecayfac"] = mp.sigma;
    snap.header_real["overcleanfac"] = mp.overclean;
    snap.header_real["eta_ohm"] = mp.eta_ohm;
    snap.header_real["eta_hall"] = mp.eta_hall;
    snap.header_real["eta_ad"] = mp.eta_ad;
  }
  const DustParams& dp = solver.dust();
  if (dp.method != DustMethod::None) {
    // grain properties (Phantom's header names), the method and the drag law
    snap.header_real["grainsize"] = dp.grain_size;
    snap.header_real["graindens"] = dp.grain_density;
    snap.header_string["dust_method"] = dust_method_name(dp.method);
    if (dp.one_fluid()) snap.header_string["dust_variable"] = evolved_dust_variable(dp);
    if (dp.two_fluid()) snap.header_string["dust_drag_integration"] = dp.implicit_drag ? "implicit" : "explicit";
    snap.header_int["ndustsmall"] = dp.one_fluid() ? 1 : 0;
    snap.header_int["ndustlarge"] = dp.two_fluid() ? 1 : 0;
  }
  {
    std::vector<double> lo = solver.box_lo(), hi = solver.box_hi();
    std::vector<bool> per = solver.box_periodic();
    const char* names[3] = {"x", "y", "z"};
    for (int d = 0; d < D; ++d) {
      snap.header_real[std::string(names[d]) + "min"] = lo[d];
      snap.header_real[std::string(names[d]) + "max"] = hi[d];
      snap.header_int[std::string("periodic_") + names[d]] = per[d] ? 1 : 0;
    }
  }
  // massoftype / npartoftype: masses must be uniform within a type (Phantom's convention).
  std::vector<double> massoftype(ntypes, 0.0);
  std::vector<long long> npartoftype(ntypes, 0);
  const Real* m = ps.data(f.m);
  for (std::size_t i = 0; i < n; ++i) {
    const int t = ps.itype[i] - 1;
    if (t < 0 || t >= ntypes) throw io::IoError("snapshot: particle type out of range");
    if (npartoftype[t] == 0) massoftype[t] = m[i];
    else if (massoftype[t] != m[i])
      throw io::IoError("snapshot: particles of one type must share one mass (Phantom massoftype)");
    ++npartoftype[t];
  }
  snap.header_real_array["massoftype"] = massoftype;
  snap.header_int_array["npartoftype"] = npartoftype;

  for (std::size_t k = 0; k < ps.nfields(); ++k) {
    const FieldRef h = ps.handle(static_cast<int>(k));
    const FieldInfo& info = ps.info(h);
    if (!info.output && !info.restart) continue;
    io::Snapshot::RealArray arr;
    arr.name = info.name;
    const bool vec3 = h.ncomp == D && D < 3 && (info.name == "xyz" || info.name == "vxyz" || info.name == "fxyz");
    arr.ncomp = vec3 ? 3 : h.ncomp;
    arr.data.assign(n * arr.ncomp, 0.0);
    for (int c = 0; c < h.ncomp; ++c) {
      const Real* a = ps.data(h, c);
      for (std::size_t i = 0; i < n; ++i) arr.data[i * arr.ncomp + c] = a[i];
    }
    snap.particle_real.push_back(std::move(arr));
  }
  // Stokes number St = t_s Omega where the scene defines an orbital frequency: the vertical disc
  // gravity's Omega, or the Keplerian sqrt(GM/R^3) of the point mass (R cylindrical in 3D)
  const ExternalForces& ext = solver.external();
  if (f.tstop.valid() && (ext.vertical_omega > 0 || ext.point_mass)) {
    io::Snapshot::RealArray st{"St", 1, std::vector<double>(n)};
    const Real* ts = ps.data(f.tstop);
    for (std::size_t i = 0; i < n; ++i) {
      double omega = ext.vertical_omega;
      if (ext.point_mass) {
        double R2 = 0;
        for (int d = 0; d < std::min(D, 2); ++d) {
          const double dx = ps.data(f.x, d)[i] - ext.centre[d];
          R2 += dx * dx;
        }
        omega = std::sqrt(ext.gm / std::pow(R2 + ext.softening * ext.softening, 1.5));
      }
      st.data[i] = ts[i] * omega;
    }
    snap.particle_real.push_back(std::move(st));
  }
  snap.particle_int8.emplace_back("itype", ps.itype);
  snap.particle_int64.emplace_back("iorig", ps.id);
  return snap;
}

void restore_snapshot(Solver& solver, const io::Snapshot& snap, const std::string& path) {
  ParticleSet& ps = solver.particles();
  const HydroFields& f = solver.fields();
  const std::size_t n = snap.npart();
  if (n == 0) throw io::IoError(path + ": snapshot holds no particles");
  auto header_int = [&](const char* key) {
    auto it = snap.header_int.find(key);
    if (it == snap.header_int.end()) throw io::IoError(path + ": header lacks '" + key + "'");
    return it->second;
  };
  auto header_real = [&](const char* key) {
    auto it = snap.header_real.find(key);
    if (it == snap.header_real.end()) throw io::IoError(path + ": header lacks '" + key + "'");
    return it->second;
  };
  if (header_int("ndim") != solver.dim()) {
    std::ostringstream os;
    os << path << ": snapshot is " << header_int("ndim") << "D but the scene is " << solver.dim() << "D";
    throw io::IoError(os.str());
  }
  // the box first (a snapshot of another problem differs there before anything else): one
  // restarted by another problem's app, or with keys that change the box, would put particles
  // outside the scene's box (or wrap them where the snapshot's box did not). Restarts of the same
  // scene give the same box to the bit; 1e-6 of the box's size lets a double snapshot restart in a
  // float build, and the reverse, while any other scene's box differs by far more
  {
    const std::vector<double> lo = solver.box_lo(), hi = solver.box_hi();
    const std::vector<bool> per = solver.box_periodic();
    const char* names[3] = {"x", "y", "z"};
    for (int d = 0; d < solver.dim(); ++d) {
      const std::string x = names[d];
      const auto ilo = snap.header_real.find(x + "min"), ihi = snap.header_real.find(x + "max");
      const auto iper = snap.header_int.find("periodic_" + x);
      if (ilo == snap.header_real.end() || ihi == snap.header_real.end() || iper == snap.header_int.end())
        continue;  // a file without the box (not written by make_snapshot): nothing to compare
      const double slo = ilo->second, shi = ihi->second;
      const bool sper = iper->second != 0;
      const double tol = 1e-6 * std::max({std::fabs(hi[d] - lo[d]), std::fabs(lo[d]), std::fabs(hi[d])});
      if (!(std::fabs(slo - lo[d]) <= tol) || !(std::fabs(shi - hi[d]) <= tol) || sper != per[d]) {
        std::ostringstream os;
        os.precision(10);
        os << path << ": the snapshot's box has " << x << " in [" << slo << ", " << shi << "]"
           << (sper ? " periodic" : "") << " but the scene's has [" << lo[d] << ", " << hi[d] << "]"
           << (per[d] ? " periodic" : "")
           << ": restart with the app and scene that wrote it (its scene_used.toml, or the snapshot's "
              "'mote_scene' header)";
        throw io::IoError(os.str());
      }
    }
  }
  // the dust and the field: a restart keeps the snapshot's particles, so it keeps their dust (dust
  // particles for two_fluid; on the mixture for one_fluid, tva and heavy, which may replace each
  // other, e.g. one_fluid by tva once t_s is below the time step, where they evolve the same
  // variable) and their magnetic field; dropping or adding either is another run
  const SnapshotDust was = snapshot_dust(snap);
  const DustParams& dp = solver.dust();
  const std::string now = dust_method_name(dp.method);
  {
    auto family = [](const std::string& m) { return m == "none" ? 0 : (m == "two_fluid" ? 2 : 1); };
    if (family(was.method) != family(now)) {
      const char* what[3] = {"no dust", "eps on the mixture's particles", "dust particles"};
      throw io::IoError(path + ": the snapshot was written with dust.method = " + was.method + " (" +
                        what[family(was.method)] + ") but the scene has dust.method = " + now + " (" +
                        what[family(now)] +
                        "): a restart continues the snapshot's particles, so it needs the same dust representation "
                        "(one_fluid, tva and heavy may replace each other)");
    }
    // the one-fluid variable held in dustevol: eps, or s = sqrt(eps rho) (tva's default); a
    // snapshot without the record (older Motes) evolved eps unless it was tva, which is not known
    const std::string var_now = evolved_dust_variable(dp);
    if (family(now) == 1 && !was.variable.empty() && was.variable != var_now)
      throw io::IoError(path + ": the snapshot's dust variable is " + was.variable + " (dust.method = " + was.method +
                        ") but the scene's is " + var_now + " (dust.method = " + now +
                        "): restart with the same variable (tva takes dust.variable = eps or sqrt_rho_eps; "
                        "one_fluid and heavy evolve eps)");
    const bool had_field = snap.find_real("Bxyz") != nullptr;
    if (had_field != solver.mhd().enabled)
      throw io::IoError(path + (had_field ? ": the snapshot carries a magnetic field (Bxyz) but the scene has "
                                            "mhd.enabled = false"
                                          : ": the snapshot has no magnetic field (Bxyz) but the scene has "
                                            "mhd.enabled = true") +
                        ": restart with the scene that wrote it (its scene_used.toml)");
  }
  // the arrays a one-fluid method carries and another may not (tva has no Delta v)
  auto dust_array = [](const std::string& name) {
    for (const char* d : {"dustevol", "ddustevol", "deltavxyz", "ddeltav", "dustfrac", "tstop"})
      if (name == d) return true;
    return false;
  };
  ps.resize(n);
  const auto* itype = snap.find_int8("itype");
  const auto* iorig = snap.find_int64("iorig");
  if (!itype || !iorig) throw io::IoError(path + ": snapshot lacks 'itype' or 'iorig' (not a Mote restart file)");
  ps.itype = *itype;
  ps.id = *iorig;
  for (std::size_t k = 0; k < ps.nfields(); ++k) {
    const FieldRef h = ps.handle(static_cast<int>(k));
    const FieldInfo& info = ps.info(h);
    if (!info.restart) continue;
    const io::Snapshot::RealArray* arr = snap.find_real(info.name);
    if (!arr)
      throw io::IoError(path + ": snapshot lacks particle array '" + info.name + "' needed to restart" +
                        (!info.missing_hint.empty() ? " " + info.missing_hint
                         : was.method != now && dust_array(info.name)
                             ? " with dust.method = " + now + " (the snapshot was written with " + was.method +
                                   ", which does not carry it: restart with dust.method = " + was.method + ")"
                             : std::string()));
    if (arr->ncomp < h.ncomp) throw io::IoError(path + ": array '" + info.name + "' has too few components");
    for (int c = 0; c < h.ncomp; ++c) {
      Real* a = ps.data(h, c);
      for (std::size_t i = 0; i < n; ++i) a[i] = static_cast<Real>(arr->data[i * arr->ncomp + c]);
    }
  }
  const auto mt = snap.header_real_array.find("massoftype");
  if (mt == snap.header_real_array.end()) throw io::IoError(path + ": header lacks 'massoftype'");
  Real* m = ps.data(f.m);
  for (std::size_t i = 0; i < n; ++i) m[i] = static_cast<Real>(mt->second.at(ps.itype[i] - 1));
  solver.set_time(header_real("time"));
  solver.set_dt(header_real("dtnext"));
  solver.set_nsteps(header_int("nstep"));
  solver.force_rebuild();
}

}  // namespace mote::app
