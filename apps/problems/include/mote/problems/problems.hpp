// The hydrodynamics test problems: scene keys, set-up, and comparison with the exact solution.
// Each app is a thin main() over one AppSpec; tests and studies use the same specs in memory.
#pragma once
#include <string>
#include <vector>

#include "mote/app/app.hpp"
#include "mote/exact/dustybox.hpp"
#include "mote/exact/dustyshock.hpp"
#include "mote/exact/dustywave.hpp"

namespace mote::problems {

struct Norms {
  double l1_rho = 0, l1_v = 0, l1_P = 0;   // volume-weighted L1 errors
  double l2_rho = 0, l2_v = 0;             // L2 errors
  std::size_t npart = 0;
};

// Sod shock tube (Sod 1978), 1D or 3D, periodic in x on [-1, 1] with the discontinuity at x = 0;
// errors over |x| <= 0.5 against the exact Riemann solution.
app::AppSpec sod_spec();
Norms sod_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// Linear sound wave (amplitude setup.amplitude, relative) travelling in +x through a periodic box,
// 1D-3D; errors after run.tmax relative to the wave's velocity amplitude c A.
app::AppSpec soundwave_spec();
Norms soundwave_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// Sedov-Taylor blast wave in 3D: energy setup.energy spread over the central particles with the
// kernel; errors in rho, v_r, P against the similarity solution inside the shock.
app::AppSpec sedov_spec();
Norms sedov_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// Uniform periodic box (the benchmark's scene): lattice with small random velocities.
app::AppSpec box_spec();

// DUSTYWAVE (1D; two_fluid, tva or heavy): L2 errors relative to the amplitude.
struct DustyWaveNorms {
  double v_gas = 0, v_dust = 0, rho_gas = 0, rho_dust = 0;  // per phase (one fluid: v_gas = v_dust = barycentric v)
  double ekin = 0, ekin_exact = 0;                        // perturbation kinetic energy per wavelength
};
app::AppSpec dustywave_spec();
exact::DustyWave dustywave_exact(const config::Scene& sc);  // the scene's exact problem
DustyWaveNorms dustywave_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// DUSTYBOX (1D-3D, two_fluid): mass-weighted mean dust minus gas velocity, and the exact problem.
app::AppSpec dustybox_spec();
double dustybox_delta_v(const Solver& s);
exact::DustyBox dustybox_exact(const config::Scene& sc);
// The seeded mode of the dusty box (setup.mode = m > 0, k = 2 pi m along x) from the particles:
// each phase's density amplitude rho_hat = (1/V) sum_a m_a exp(-i k x_a) (the mode of the mass
// itself, no kernel; one fluid: m_a (1 - eps_a) and m_a eps_a) and its velocity amplitude
// (p_hat - v0 rho_hat) / rho0 from the momentum's, with v0, rho0 the phase's means.
exact::DustyBoxMode dustybox_mode_amplitudes(const Solver& s, int mode);
// The mode as the scene seeds it (rho_d amplitude A rho_d / 2 of exp(ikx), nothing else) at
// t = 0, and by the linearised equations (exact::dustybox_mode) at t > 0.
exact::DustyBoxMode dustybox_mode_exact(const config::Scene& sc, double t);
// The same at each of the ascending times, by one integration through them.
std::vector<exact::DustyBoxMode> dustybox_mode_exact(const config::Scene& sc, const std::vector<double>& times);

// DUSTYSHOCK (1D isothermal, any dust method): volume-weighted L1 errors over |x| <= 0.5 against
// the decoupled (K = 0) or strong-coupling (K > 0) reference.
struct DustyShockNorms {
  double rho_gas = 0, v_gas = 0, rho_dust = 0, v_dust = 0;
};
app::AppSpec dustyshock_spec();
DustyShockNorms dustyshock_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// DUSTYSETTLE (1D column, Epstein drag, any dust method): mean dust settling velocity over the
// terminal velocity -Omega^2 z t_s in 0.3 H < |z| < 1.5 H.
app::AppSpec dustysettle_spec();
double dustysettle_ratio(const Solver& s, const config::Scene& sc);

// DUSTYDIFFUSE (3D, particles fixed, tva): L1 (l1_rho) and L2 (l2_rho) errors of eps.
app::AppSpec dustydiffuse_spec();
Norms dustydiffuse_errors(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

// ALFVENWAVE (2D, MHD): circularly polarised Alfven wave at 30 degrees (Toth 2000), v_A = 1,
// period 1; the L2 error of the transverse field (in-plane and out of plane) over the amplitude.
app::AppSpec alfvenwave_spec();
double alfvenwave_error(const Solver& s, const config::Scene& sc);

// ORSZAGTANG (2D, or a 3D slab with setup.nz layers; MHD): the Orszag-Tang vortex.
app::AppSpec orszagtang_spec();

// BRIOWU (1.5D MHD shock tube, gamma = 2, t = 0.1): the profile sorted in x, L1 distances over
// |x| <= 0.5 from a reference profile (rho, P, vx, vy, By), and plateau medians against the
// tabulated standard solution.
struct BrioWuProfile {
  std::vector<double> x, rho, P, vx, vy, By;
};
struct BrioWuPlateau {
  std::string name;
  double measured, expected;
};
app::AppSpec briowu_spec();
BrioWuProfile briowu_profile(const Solver& s);
BrioWuProfile briowu_read(const std::string& csv_path);
std::vector<double> briowu_l1(const BrioWuProfile& p, const BrioWuProfile& ref);
std::vector<BrioWuPlateau> briowu_plateaus(const BrioWuProfile& p);

// MHDWAVE (1.5D, MHD): B_y = A sin(2 pi x) on a uniform B_x, started at rest: a standing Alfven
// wave damped by Ohmic/ambipolar diffusion, or (B_x = 0) pure decay. The sin-projection of B_y
// and the linear analytic amplitude.
app::AppSpec mhdwave_spec();
double mhdwave_amplitude(const Solver& s);
double mhdwave_exact(const config::Scene& sc, const MhdParams& p, double t);

// ROTOR (2D, MHD): Balsara & Spicer (1999) as in ndspmhd (no taper), gamma = 1.4, t = 0.15.
app::AppSpec rotor_spec();

// DIVBLOB (2D, MHD): a blob of div B != 0 advected at v = (1, 1) (Dedner et al. 2002; TP2012);
// divb_energy: the divergence energy sum_a (m_a/rho_a) (h_a div B_a)^2 / 2.
app::AppSpec divblob_spec();
double divb_energy(const Solver& s);

// z with erf(z / sqrt(2)) = y, |y| < 1 (Newton on the error function): equal-mass Gaussian layers.
double gauss_quantile(double y);

// DUSTYDISC (3D protoplanetary disc in au, M_sun, G = 1; Epstein grains of setup.grain_size_cm):
// in midplane annuli (|z| < H/2) the mass-weighted dust radial velocity, absolute and relative to
// the gas, against Nakagawa, Sekiya & Hayashi (1986) at the measured midplane gas density; and
// the settling speed relative to the gas over 0.3 H < |z| < 1.5 H where St <= 0.03, against the
// terminal velocity t_s (dP/dz)/rho_g from the SPH pressure force and against its hydrostatic
// value -t_s Omega^2 z.
// Measured for the methods that carry the dust velocity (two_fluid, one_fluid).
struct DiscChecks {
  struct Annulus {
    double R = 0, St = 0;
    double dlnP_dlnR = 0;                 // measured midplane pressure gradient
    double vr_dust = 0, vr_dust_nsh = 0;  // absolute
    double vr_rel = 0, vr_rel_nsh = 0;    // dust minus gas
  };
  std::string method;
  bool measured = false;
  std::vector<Annulus> annuli;
  // mass-weighted (v_z dust - gas) over the terminal velocity t_s (dP/dz)/rho_g from the SPH
  // pressure force, and over its hydrostatic value -t_s Omega^2 z
  double settling_ratio = 0, settling_ratio_hydrostatic = 0, settling_st_max = 0;
  std::string table;  // Markdown, for the app and the note
};
app::AppSpec dustydisc_spec();
DiscChecks dustydisc_checks(const Solver& s, const config::Scene& sc, const std::string& csv_path = "");

}  // namespace mote::problems
