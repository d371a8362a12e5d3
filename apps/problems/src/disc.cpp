// DUSTYDISC: a 3D protoplanetary disc in au, solar masses and G = 1 (time unit 1 yr / 2 pi) around
// a 1 M_sun point mass. Gas from r_in to r_out with Sigma ~ R^-1, locally isothermal c_s ~ R^-1/4,
// H/R = h_over_r at r_ref; dust-to-gas 0.01 of grains of one size (Epstein drag). The gas starts in
// pressure-supported rotation, the dust Keplerian. Checks: the dust radial drift in midplane annuli
// against Nakagawa, Sekiya & Hayashi (1986), and the settling speed against -t_s Omega^2 z.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "mote/problems/problems.hpp"

namespace mote::problems {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kAuCm = 1.495978707e13;
constexpr double kMsunG = 1.98847e33;
const double kRhoUnit = kMsunG / (kAuCm * kAuCm * kAuCm);  // g/cm^3 per code density
constexpr double kSettleStMax = 0.03;  // the settling check: where the terminal velocity holds

struct DiscModel {
  double r_in, r_out, mdisc, d2g, hr0, r_ref;
  double cs(double R) const { return hr0 * std::sqrt(1.0 / r_ref) * std::pow(R / r_ref, -0.25); }
  double omega(double R) const { return std::pow(R, -1.5); }
  double H(double R) const { return cs(R) / omega(R); }
  double sigma(double R) const { return mdisc / (2 * kPi * (r_out - r_in) * R); }  // gas
  double rho_mid(double R) const { return sigma(R) / (std::sqrt(2 * kPi) * H(R)); }
  // d ln P / d ln R in the midplane: Sigma ~ R^-1, H ~ R^5/4, c_s^2 ~ R^-1/2
  static constexpr double dlnP_dlnR_mid = -1.0 - 1.25 - 0.5;
};

DiscModel disc_model(const config::Scene& sc) {
  return {sc.get_real("setup.r_in"), sc.get_real("setup.r_out"), sc.get_real("setup.disc_mass"),
          sc.get_real("setup.dust_to_gas"), sc.get_real("setup.h_over_r"), sc.get_real("setup.r_ref")};
}

}  // namespace

app::AppSpec dustydisc_spec() {
  app::AppSpec spec;
  spec.name = "mote-dustydisc";
  spec.description = "3D dusty protoplanetary disc (au, M_sun, G = 1): radial drift against NSH, settling";
  spec.defaults.tmax = 30.0;
  spec.defaults.dtout = 10.0;
  spec.defaults.alpha = 0.1;
  spec.defaults.alpha_u = 0.0;
  spec.defaults.eos = "locally_isothermal";
  spec.defaults.kernel = "M4";
  spec.defaults.dust_method = "auto";
  spec.defaults.drag = "epstein";
  spec.defaults.accretion_radius = 0.8;  // au: gas spiralling inside the inner edge is removed
  spec.add_keys = [](config::Schema& s) {
    using config::above;
    s.add_int("setup.n", 100000, "particles", "gas particles (one-fluid: mixture particles)", 100);
    s.add_int("setup.n_dust", 0, "particles", "two_fluid: dust particles (0: as many as gas)", 0);
    s.add_real("setup.r_in", 1.0, "au", "inner radius", above(0.0));
    s.add_real("setup.r_out", 150.0, "au", "outer radius", above(0.0));
    s.add_real("setup.disc_mass", 0.05, "M_sun", "gas mass", above(0.0));
    s.add_real("setup.dust_to_gas", 0.01, "", "dust-to-gas ratio", above(0.0));
    s.add_real("setup.h_over_r", 0.05, "", "aspect ratio H/R at setup.r_ref", above(0.0));
    s.add_real("setup.r_ref", 10.0, "au", "radius of setup.h_over_r", above(0.0));
    s.add_real("setup.grain_size_cm", 0.1, "cm", "grain radius (1e-4 .. 1)", above(0.0));
    s.add_real("setup.grain_density_cgs", 3.0, "g/cm^3", "intrinsic grain density", above(0.0));
    s.add_int("setup.seed", 0, "", "offset into the quasi-random (Halton) sequence of positions", 0);
    s.add_real("analysis.r_min", 10.0, "au", "inner edge of the checked annuli", above(0.0));
    s.add_real("analysis.r_max", 60.0, "au", "outer edge of the checked annuli", above(0.0));
    s.add_int("analysis.nbins", 5, "", "annuli between analysis.r_min and analysis.r_max", 1, 100);
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 3);
    if (c.dust.method == DustMethod::None)
      throw config::ConfigError(sc.where("dust.method") + ": key 'dust.method' must name a dust method (or auto) for mote-dustydisc");
    if (c.hydro.eos != Eos::LocallyIsothermal)
      throw config::ConfigError(sc.where("hydro.eos") + ": key 'hydro.eos' must be locally_isothermal for mote-dustydisc");
    if (c.dust.drag != DragLaw::Epstein)
      throw config::ConfigError(sc.where("dust.drag") + ": key 'dust.drag' must be epstein for mote-dustydisc");
    const DiscModel d = disc_model(sc);
    if (!(d.r_in < d.r_out))
      throw config::ConfigError(sc.where("setup.r_out") + ": key 'setup.r_out' must be larger than setup.r_in");
    c.hydro.cs0 = static_cast<Real>(d.cs(d.r_ref));
    c.hydro.q_cs = Real(0.25);
    c.hydro.r0 = static_cast<Real>(d.r_ref);
    c.external.point_mass = true;
    c.external.gm = 1;
    c.dust.grain_size = static_cast<Real>(sc.get_real("setup.grain_size_cm") / kAuCm);
    c.dust.grain_density = static_cast<Real>(sc.get_real("setup.grain_density_cgs") / kRhoUnit);
    const double L = 4 * d.r_out;
    c.box_lo = {-L, -L, -L};
    c.box_hi = {L, L, L};
    c.periodic = {false, false, false};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const DiscModel d = disc_model(sc);
    const std::size_t n = static_cast<std::size_t>(sc.get_int("setup.n"));
    const bool two = s.dust().two_fluid(), full = s.dust().full_one_fluid();
    std::size_t nd = static_cast<std::size_t>(sc.get_int("setup.n_dust"));
    if (nd == 0) nd = n;
    const double hfact = s.params().hfact;
    // Low-discrepancy (Halton, bases 2, 3, 5) positions: Sigma R dR is uniform in R, phi uniform,
    // z Gaussian with the local H (|z| < 3.5 H). Random positions would seed density noise of
    // N^-1/2 per kernel, whose velocity noise would swamp a drift of metres per second.
    const std::uint64_t skip = static_cast<std::uint64_t>(sc.get_int("setup.seed")) * 7919;
    auto halton = [](std::uint64_t k, unsigned base) {
      double f = 1, r = 0;
      for (; k > 0; k /= base) {
        f /= base;
        r += f * double(k % base);
      }
      return r;
    };
    std::uint64_t seq = skip + 1;
    const double zcut = std::erf(3.5 / std::sqrt(2.0));
    auto sample = [&](std::size_t count, double mass, double rho_scale, int itype, bool dust_velocity) {
      ParticleSet& ps = s.particles();
      const HydroFields& f = s.fields();
      const std::size_t first = ps.size();
      std::vector<std::vector<double>> pts(count);
      std::vector<double> hs(count);
      for (std::size_t k = 0; k < count; ++k, ++seq) {
        const double R = d.r_in + (d.r_out - d.r_in) * halton(seq, 2), phi = 2 * kPi * halton(seq, 3);
        const double g = gauss_quantile(zcut * (2 * halton(seq, 5) - 1));
        const double z = g * d.H(R);
        pts[k] = {R * std::cos(phi), R * std::sin(phi), z};
        const double rho = rho_scale * d.rho_mid(R) * std::exp(-0.5 * g * g);
        hs[k] = hfact * std::cbrt(mass / rho);
      }
      app::add_particles(s, pts, mass, 1.0);
      for (std::size_t k = 0; k < count; ++k) {
        const std::size_t i = first + k;
        ps.data(f.h)[i] = static_cast<Real>(hs[k]);
        ps.itype[i] = static_cast<std::int8_t>(itype);
        const double x = pts[k][0], y = pts[k][1], z = pts[k][2];
        const double R = std::hypot(x, y), r = std::sqrt(R * R + z * z);
        const double vk2 = R * R / (r * r * r);  // GM R^2 / r^3: Keplerian at height z
        const double cs2 = d.cs(R) * d.cs(R), zh = z / d.H(R);
        const double vg = std::sqrt(std::max(0.0, vk2 + cs2 * (DiscModel::dlnP_dlnR_mid + 1.25 * zh * zh)));
        const double vd = std::sqrt(vk2);
        double vphi = dust_velocity ? vd : vg;
        if (!two) {  // one fluid: the barycentre, and Delta v = v_d - v_g for the full form
          const double eps = d.d2g / (1 + d.d2g);
          vphi = (1 - eps) * vg + eps * vd;
          if (full) {
            ps.data(f.deltav, 0)[i] = static_cast<Real>(-(vd - vg) * y / R);
            ps.data(f.deltav, 1)[i] = static_cast<Real>((vd - vg) * x / R);
            ps.data(f.deltav, 2)[i] = 0;
          }
        }
        ps.data(f.v, 0)[i] = static_cast<Real>(-vphi * y / R);
        ps.data(f.v, 1)[i] = static_cast<Real>(vphi * x / R);
        ps.data(f.v, 2)[i] = 0;
      }
    };
    if (two) {
      sample(n, d.mdisc / double(n), 1.0, 1, false);
      sample(nd, d.d2g * d.mdisc / double(nd), d.d2g, 7, true);
    } else {
      sample(n, (1 + d.d2g) * d.mdisc / double(n), 1 + d.d2g, 1, false);
      Real* eps = s.particles().data(s.fields().eps);
      std::fill(eps, eps + s.particles().size(), static_cast<Real>(d.d2g / (1 + d.d2g)));
    }
    // Rotation in balance with the SPH forces themselves: one derivative pass, then the gas (or
    // the mixture) gets v_phi^2 = -R a_R, so the discrete pressure gradient, not the model's, sets
    // the pressure support; an analytic profile would leave an epicyclic oscillation of each
    // annulus larger than the drift. The dust stays Keplerian.
    s.initialise();
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (two && ps.itype[i] == 7) continue;
      const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i], z = ps.data(f.x, 2)[i];
      const double R = std::hypot(x, y), r = std::sqrt(R * R + z * z);
      const double aR = (ps.data(f.a, 0)[i] * x + ps.data(f.a, 1)[i] * y) / R;
      const double vphi = std::sqrt(std::max(0.0, -aR * R));
      ps.data(f.v, 0)[i] = static_cast<Real>(-vphi * y / R);
      ps.data(f.v, 1)[i] = static_cast<Real>(vphi * x / R);
      if (full) {  // the dust Keplerian: Delta v = v_K - v_g
        const double eps = ps.data(f.eps)[i], vk = std::sqrt(R * R / (r * r * r));
        const double vg = (vphi - eps * vk) / (1 - eps);  // v = (1 - eps) v_g + eps v_d, v_d = v_K
        ps.data(f.deltav, 0)[i] = static_cast<Real>(-(vk - vg) * y / R);
        ps.data(f.deltav, 1)[i] = static_cast<Real>((vk - vg) * x / R);
      }
    }
  };
  spec.analyse = [](Solver& s, const config::Scene& sc, const std::string& out) {
    const DiscChecks c = dustydisc_checks(s, sc, out + "/dustydisc_drift.csv");
    std::cout << c.table << "wrote " << out << "/dustydisc_drift.csv\n";
    // maps from the last HDF5 snapshot
    std::string last;
    const std::string prefix = sc.get_string("run.prefix") + "_";
    for (const auto& e : std::filesystem::directory_iterator(out)) {
      const std::string name = e.path().filename().string();
      if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".h5" && name > last) last = name;
    }
    if (last.empty()) {
      std::cout << "note: no HDF5 snapshot in " << out << " to plot (run.format = hdf5 or both)\n";
      return 0;
    }
    const std::string png = out + "/dustydisc.png";
    const std::string cmd = "/usr/bin/python3 '" + app::source_dir() + "/scripts/plot_disc.py' '" + out + "/" + last +
                            "' '" + png + "' '" + out + "/dustydisc_drift.csv' > /dev/null 2>&1";
    if (std::filesystem::exists("/usr/bin/python3") && std::system(cmd.c_str()) == 0)
      std::cout << "wrote " << png << " (from " << last << ")\n";
    else
      std::cout << "note: no plot (needs /usr/bin/python3 with h5py and matplotlib)\n";
    return 0;
  };
  return spec;
}

DiscChecks dustydisc_checks(const Solver& solver, const config::Scene& sc, const std::string& csv_path) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const DiscModel d = disc_model(sc);
  const DustParams& dp = s.dust();
  const bool two = dp.two_fluid(), full = dp.full_one_fluid();
  const double rmin = sc.get_real("analysis.r_min"), rmax = sc.get_real("analysis.r_max");
  const int nb = static_cast<int>(sc.get_int("analysis.nbins"));
  const double s_code = dp.grain_size, rho_s = dp.grain_density;
  DiscChecks c;
  c.method = dust_method_name(dp.method);
  c.measured = two || full;
  struct Bin {
    double md = 0, mg = 0, vrd = 0, vrg = 0, rho_g = 0, ng = 0, R = 0;
  };
  std::vector<Bin> bins(nb);
  // settling: |z| in (0.3, 1.5) H over the whole checked range, where St <= kSettleStMax
  double set_num = 0, set_den = 0, set_denp = 0, set_stmax = 0;
  const double lr0 = std::log(rmin), dlr = (std::log(rmax) - lr0) / nb;
  // per particle: gas and dust velocity, masses, the gas density
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i], z = ps.data(f.x, 2)[i];
    const double R = std::hypot(x, y);
    if (R < rmin || R >= rmax) continue;
    const int b = std::min(nb - 1, static_cast<int>((std::log(R) - lr0) / dlr));
    const double H = d.H(R), m = ps.data(f.m)[i], rho = ps.data(f.rho)[i];
    double vg[3], vd[3], mg = 0, md = 0, rhog = 0;
    bool has_g = true, has_d = true;
    for (int k = 0; k < 3; ++k) vg[k] = vd[k] = ps.data(f.v, k)[i];
    if (two) {
      has_g = ps.itype[i] == 1;
      has_d = !has_g;
      (has_g ? mg : md) = m;
      rhog = has_g ? rho : 0;
    } else {
      const double eps = ps.data(f.eps)[i];
      for (int k = 0; k < 3; ++k) {
        const double dv = full ? double(ps.data(f.deltav, k)[i]) : 0.0;
        vg[k] -= eps * dv;
        vd[k] += (1 - eps) * dv;
      }
      mg = (1 - eps) * m;
      md = eps * m;
      rhog = (1 - eps) * rho;
    }
    const double vrg = (vg[0] * x + vg[1] * y) / R, vrd = (vd[0] * x + vd[1] * y) / R;
    Bin& B = bins[b];
    if (std::fabs(z) < 0.5 * H) {
      if (has_g) {
        B.mg += mg;
        B.vrg += mg * vrg;
        B.rho_g += rhog;
        B.ng += 1;
        B.R += R;
      }
      if (has_d) {
        B.md += md;
        B.vrd += md * vrd;
      }
    }
    // settling: relative vertical velocity against the terminal velocity t_s (dP/dz)/rho_g, from
    // the SPH pressure force itself ((g - a)/(1 - eps) for the mixture, g = -z/r^3), and against
    // its hydrostatic value -t_s Omega^2 z (two-fluid: slabs of z/H below)
    if (!two && std::fabs(z) > 0.3 * H && std::fabs(z) < 1.5 * H) {
      const double vth = std::sqrt(8 / kPi) * d.cs(R);
      const double ts = rho_s * s_code / (rho * vth);
      const double w2 = 1.0 / (R * R * R), r = std::sqrt(R * R + z * z);
      const double eps = ps.data(f.eps)[i], gz = -z / (r * r * r);
      if (ts * std::sqrt(w2) > kSettleStMax) continue;
      set_stmax = std::max(set_stmax, ts * std::sqrt(w2));
      // both hemispheres settle towards z = 0: weight by sign(z), or the sums cancel
      const double sz = z > 0 ? 1.0 : -1.0;
      set_num += sz * m * (vd[2] - vg[2]);
      set_den += sz * m * (-ts * w2 * z);
      set_denp += sz * m * ts * (gz - ps.data(f.a, 2)[i]) / (1 - eps);
    }
  }
  if (two) {
    // settling with separate particles: in thin slabs of z/H, mean dust minus mean gas v_z
    const int nz = 12;
    std::vector<double> mgz(2 * nz), vgz(2 * nz), mdz(2 * nz), vdz(2 * nz), tsz(2 * nz), tpz(2 * nz);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const double x = ps.data(f.x, 0)[i], y = ps.data(f.x, 1)[i], z = ps.data(f.x, 2)[i];
      const double R = std::hypot(x, y);
      if (R < rmin || R >= rmax) continue;
      const double zh = z / d.H(R);
      if (std::fabs(zh) <= 0.3 || std::fabs(zh) >= 1.5) continue;
      const int k = std::clamp(static_cast<int>((zh + 1.5) / 3.0 * 2 * nz), 0, 2 * nz - 1);
      const double m = ps.data(f.m)[i], vz = ps.data(f.v, 2)[i];
      if (ps.itype[i] == 1) {
        const double vth = std::sqrt(8 / kPi) * d.cs(R), rho = ps.data(f.rho)[i];
        const double ts = rho_s * s_code / (rho * (1 + d.d2g) * vth);
        if (ts * std::pow(R, -1.5) > kSettleStMax) continue;
        mgz[k] += m;
        vgz[k] += m * vz;
        tsz[k] += m * (-ts * z / (R * R * R));
        const double r = std::sqrt(R * R + z * z);
        tpz[k] += m * ts * (-z / (r * r * r) - ps.data(f.a, 2)[i]);
        set_stmax = std::max(set_stmax, ts * std::pow(R, -1.5));
      } else {
        mdz[k] += m;
        vdz[k] += m * vz;
      }
    }
    for (int k = 0; k < 2 * nz; ++k) {
      if (mgz[k] <= 0 || mdz[k] <= 0) continue;
      const double rel = vdz[k] / mdz[k] - vgz[k] / mgz[k], term = tsz[k] / mgz[k];
      const double sz = k >= nz ? 1.0 : -1.0;  // slab above or below the midplane
      set_num += sz * mdz[k] * rel;
      set_den += sz * mdz[k] * term;
      set_denp += sz * mdz[k] * tpz[k] / mgz[k];
    }
  }
  c.settling_ratio_hydrostatic = set_den != 0 ? set_num / set_den : 0;
  c.settling_ratio = set_denp != 0 ? set_num / set_denp : 0;
  c.settling_st_max = set_stmax;

  std::ostringstream tab;
  tab << std::setprecision(3);
  tab << "dustydisc (" << c.method << ", grains " << sc.get_real("setup.grain_size_cm") << " cm, t = " << s.time()
      << " = " << s.time() / (2 * kPi) << " yr):\n"
      << "| R (au) | St (midplane) | dlnP/dlnR | v_R dust | NSH v_R dust | ratio | v_R dust - gas | NSH | ratio |\n"
      << "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<std::vector<double>> rows;
  // the midplane pressure gradient as measured: ln(rho_g c_s^2) between neighbouring annuli
  std::vector<int> used;
  std::vector<double> lnR, lnP;
  for (int b = 0; b < nb; ++b) {
    const Bin& B = bins[b];
    if (B.ng < 2 || B.md <= 0) continue;
    const double R = B.R / B.ng;
    used.push_back(b);
    lnR.push_back(std::log(R));
    lnP.push_back(std::log(B.rho_g / B.ng * d.cs(R) * d.cs(R)));
  }
  for (std::size_t u = 0; u < used.size(); ++u) {
    const Bin& B = bins[used[u]];
    DiscChecks::Annulus a;
    a.R = B.R / B.ng;
    const double rhog = B.rho_g / B.ng, cs = d.cs(a.R), om = d.omega(a.R);
    const double tf = rho_s * s_code / (rhog * std::sqrt(8 / kPi) * cs);  // one grain in the gas
    a.St = tf * om;
    const std::size_t lo = u > 0 ? u - 1 : u, hi = u + 1 < used.size() ? u + 1 : u;
    a.dlnP_dlnR = hi > lo ? (lnP[hi] - lnP[lo]) / (lnR[hi] - lnR[lo]) : DiscModel::dlnP_dlnR_mid;
    const double delta = -0.5 * cs * cs / (a.R * om) * a.dlnP_dlnR;  // eta v_K
    const double den = a.St * a.St + (1 + d.d2g) * (1 + d.d2g);
    a.vr_dust_nsh = -2 * a.St * delta / den;
    a.vr_rel_nsh = -2 * a.St * delta * (1 + d.d2g) / den;
    a.vr_dust = B.vrd / B.md;
    a.vr_rel = a.vr_dust - B.vrg / B.mg;
    c.annuli.push_back(a);
    tab << "| " << a.R << " | " << a.St << " | " << a.dlnP_dlnR << " | " << a.vr_dust << " | " << a.vr_dust_nsh << " | "
        << a.vr_dust / a.vr_dust_nsh << " | " << a.vr_rel << " | " << a.vr_rel_nsh << " | " << a.vr_rel / a.vr_rel_nsh
        << " |\n";
    rows.push_back({a.R, a.St, a.dlnP_dlnR, a.vr_dust, a.vr_dust_nsh, a.vr_rel, a.vr_rel_nsh});
  }
  tab << "settling, " << rmin << "-" << rmax << " au, 0.3 H < |z| < 1.5 H, St <= " << kSettleStMax << ": (v_z dust - gas) / (t_s dP/dz / rho_g) = "
      << c.settling_ratio << "; / (-t_s Omega^2 z) = " << c.settling_ratio_hydrostatic << " (St up to "
      << c.settling_st_max << ")\n";
  if (!c.measured)
    tab << "(" << c.method << " carries no Delta v on the particles: the drift and settling columns are not measured)\n";
  c.table = tab.str();
  if (!csv_path.empty())
    app::write_csv(csv_path,
                   {"dusty disc, method " + c.method + ", t = " + std::to_string(s.time()),
                    "settling ratio " + std::to_string(c.settling_ratio) + " (hydrostatic " +
                        std::to_string(c.settling_ratio_hydrostatic) + ")"},
                   {"R", "St", "dlnP_dlnR", "vr_dust", "vr_dust_nsh", "vr_rel", "vr_rel_nsh"}, rows);
  return c;
}

}  // namespace mote::problems
