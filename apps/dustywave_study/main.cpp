// mote-dustywave-study: the resolution study of Laibe & Price (2012a, Figs. 8-9) in one command.
// The dusty wave at K = 100 (dust-to-gas 1, t_s = 0.005) with the two-fluid and the one-fluid
// methods (full, and terminal-velocity) at 32 ... 1024 particles per wavelength: kinetic energy against time
// over the exact curve (resolution_ke.csv, resolution_ke.png) and a table of N, L2 error, wall time
// and particles/s per method (resolution_table.csv and .md).
//   mote-dustywave-study [--out DIR] [--backend B] [--threads N] [key=value ...]
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "mote/exact/exact.hpp"
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) {
  using namespace mote;
  config::CommandLine cl;
  try {
    cl = config::parse_command_line(argc, argv);
  } catch (const config::ConfigError& e) {
    std::cerr << "mote-dustywave-study: error: " << e.what() << "\n";
    return 2;
  }
  if (cl.help) {
    std::cout << "mote-dustywave-study: Laibe & Price (2012a) resolution study of the dusty wave at K = 100\n"
                 "  --out DIR, --backend, --threads; key=value overrides of mote-dustywave's scene keys\n"
                 "  (study.sizes is fixed at 32 64 128 256 512 1024 per wavelength)\n";
    return 0;
  }
  const std::string out = cl.out_dir == "out" ? "out/dustywave_study" : cl.out_dir;
  std::filesystem::create_directories(out);
  const ExecutionSpace ex = ExecutionSpace::create(parse_backend(cl.backend), cl.threads);
  const app::AppSpec spec = problems::dustywave_spec();
  const config::Schema schema = app::make_schema(spec);
  const int sizes[] = {32, 64, 128, 256, 512, 1024};
  const char* methods[] = {"two_fluid", "one_fluid", "tva"};

  std::ofstream ke(out + "/resolution_ke.csv.tmp");
  ke << "# dusty wave, K = 100, dust-to-gas 1: perturbation kinetic energy per wavelength\n"
        "method,N,t,ekin,ekin_exact\n"
     << std::setprecision(10);
  std::ostringstream table;
  table << "method,N,L2_v_gas_over_A,L2_v_dust_over_A,E_over_E_exact,wall_s,particle_updates_per_s\n";
  std::ostringstream md;
  md << "| method | N / wavelength | L2(v_gas)/A | L2(v_dust)/A | E/E_exact at t_end | wall (s) | particle updates/s |\n"
        "|---|---|---|---|---|---|---|\n";
  for (const char* method : methods) {
    for (int nx : sizes) {
      std::vector<std::string> ov = {"dust.K=100", std::string("dust.method=") + method, "setup.nx=" + std::to_string(nx)};
      ov.insert(ov.end(), cl.overrides.begin(), cl.overrides.end());
      const config::Scene sc = config::Scene::load(schema, cl.scene_path, ov);
      auto s = make_solver(spec.configure(sc), ex);
      spec.setup(*s, sc);
      s->initialise();
      const exact::DustyWaveSolution exsol = exact::solve_dustywave(problems::dustywave_exact(sc));
      const double tmax = sc.get_real("run.tmax");
      const int nsample = 100;
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k <= nsample; ++k) {
        const double tk = tmax * k / nsample;
        while (s->time() < tk - 1e-12) s->step(tk - s->time());
        const Diagnostics d = s->diagnostics();
        ke << method << "," << nx << "," << s->time() << "," << d.ekin << "," << exsol.kinetic_energy(s->time()).total << "\n";
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const problems::DustyWaveNorms e = problems::dustywave_errors(*s, sc);
      const double rate = double(s->particles().size()) * s->nsteps() / wall;
      table << method << "," << nx << "," << e.v_gas << "," << e.v_dust << "," << e.ekin / e.ekin_exact << "," << wall << ","
            << rate << "\n";
      md << "| " << method << " | " << nx << " | " << std::setprecision(3) << e.v_gas << " | " << e.v_dust << " | "
         << e.ekin / e.ekin_exact << " | " << wall << " | " << rate << " |\n";
      std::cout << method << " N=" << nx << ": L2(v_gas)/A " << e.v_gas << ", E/E_exact " << e.ekin / e.ekin_exact
                << ", " << wall << " s, " << rate << " particle updates/s\n"
                << std::flush;
    }
  }
  ke.close();
  std::filesystem::rename(out + "/resolution_ke.csv.tmp", out + "/resolution_ke.csv");
  std::ofstream(out + "/resolution_table.csv") << table.str();
  std::ofstream(out + "/resolution_table.md") << md.str();
  std::cout << "\n" << md.str() << "\nwrote " << out << "/resolution_table.csv, .md and resolution_ke.csv\n";
  const std::string script = app::source_dir() + "/scripts/plot_resolution.py";
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out + "/resolution_ke.csv' '" + out + "/resolution_ke.png'";
  if (std::filesystem::exists("/usr/bin/python3") && std::system(cmd.c_str()) == 0)
    std::cout << "wrote " << out << "/resolution_ke.png\n";
  return 0;
}
