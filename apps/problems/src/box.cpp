// Uniform periodic 3D box (the benchmark's scene): a cubic lattice with small random velocities,
// optionally dusty (one-fluid eps, or a second lattice of dust particles for two-fluid).
#include <cmath>
#include <cstdint>

#include "mote/problems/problems.hpp"

namespace mote::problems {

app::AppSpec box_spec() {
  app::AppSpec spec;
  spec.name = "mote-box";
  spec.description = "uniform periodic 3D box with small random velocities (the benchmark scene)";
  spec.defaults.tmax = 0.01;
  spec.defaults.dtout = 0.01;
  spec.add_keys = [](config::Schema& s) {
    s.add_int("setup.nx", 32, "particles per unit length", "lattice resolution (nx^3 particles)", 4);
    s.add_real("setup.vrandom", 1e-2, "code velocity", "amplitude of the random velocities", config::at_least(0.0));
    s.add_real("setup.dust_to_gas", 0.0, "", "dust-to-gas ratio (with a dust method): eps for one fluid, a dust lattice for two fluid",
               config::at_least(0.0));
    s.add_int("setup.seed", 1, "", "random seed");
    s.add_real("setup.vbulk", 0.0, "code velocity", "a uniform velocity along (1, 1, 1)/sqrt(3) added to every particle (Galilean invariance; the list check)");
  };
  spec.configure = [](const config::Scene& sc) {
    SolverConfig c = app::solver_config_from_scene(sc, 3);
    c.box_lo = {0.0, 0.0, 0.0};
    c.box_hi = {1.0, 1.0, 1.0};
    c.periodic = {true, true, true};
    return c;
  };
  spec.setup = [](Solver& s, const config::Scene& sc) {
    const double dx = 1.0 / sc.get_int("setup.nx");
    const double d2g = sc.get_real("setup.dust_to_gas");
    const bool one = s.dust().one_fluid(), two = s.dust().two_fluid();
    app::add_particles(s, app::cubic_lattice(3, s.box_lo(), s.box_hi(), dx), (one ? 1 + d2g : 1.0) * dx * dx * dx,
                       s.params().hfact * dx);
    ParticleSet& ps = s.particles();
    const HydroFields& f = s.fields();
    if (one)
      for (std::size_t i = 0; i < ps.size(); ++i) ps.data(f.eps)[i] = static_cast<Real>(d2g / (1 + d2g));
    if (two && d2g > 0) app::add_dust_lattice(s, s.box_lo(), s.box_hi(), dx, d2g * dx * dx * dx, s.params().hfact * dx);
    const double amp = sc.get_real("setup.vrandom");
    const double vb = sc.get_real("setup.vbulk") / std::sqrt(3.0);
    std::uint64_t state = static_cast<std::uint64_t>(sc.get_int("setup.seed")) * 0x9E3779B97F4A7C15ULL + 1;
    auto uniform = [&] {  // splitmix64: reproducible on every platform
      std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
      z ^= z >> 31;
      return (z >> 11) * (1.0 / 9007199254740992.0);
    };
    for (std::size_t i = 0; i < ps.size(); ++i) {
      for (int d = 0; d < 3; ++d) ps.data(f.v, d)[i] = static_cast<Real>(vb + amp * (2 * uniform() - 1));
      if (f.u.valid()) ps.data(f.u)[i] = ps.itype[i] == 1 ? 1 : 0;
    }
  };
  spec.analyse = nullptr;
  return spec;
}

}  // namespace mote::problems
