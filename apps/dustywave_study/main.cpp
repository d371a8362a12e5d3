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

#include "mote/app/app.hpp"
#include "mote/exact/exact.hpp"
#include "mote/io/io.hpp"
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) {
  using namespace mote;
  config::CommandLine cl;
  try {
    cl = config::parse_command_line(argc, argv);
  } catch (const config::ConfigError& e) {
    std::cerr << "mote-dustywave-study: error: " << e.what() << "\n";
    return app::kExitBadInput;
  }
  if (cl.help) {
    std::cout << "mote-dustywave-study: Laibe & Price (2012a) resolution study of the dusty wave at K = 100\n"
                 "  --out DIR, --backend, --threads; key=value overrides of mote-dustywave's scene keys\n"
                 "  (study.sizes is fixed at 32 64 128 256 512 1024 per wavelength)\n";
    app::print_exit_statuses(std::cout);
    return app::kExitOk;
  }
  const std::string out = cl.out_dir == "out" ? "out/dustywave_study" : cl.out_dir;
  const int sizes[] = {32, 64, 128, 256, 512, 1024};
  const char* methods[] = {"two_fluid", "one_fluid", "tva"};
  std::string running;  // the run under way, for a message that stops the study
  try {
    const ExecutionSpace ex = ExecutionSpace::create(parse_backend(cl.backend), cl.threads);
    const app::AppSpec spec = problems::dustywave_spec();
    const config::Schema schema = app::make_schema(spec);
    auto scene_of = [&](const char* method, int nx) {
      std::vector<std::string> ov = {"dust.K=100", std::string("dust.method=") + method, "setup.nx=" + std::to_string(nx)};
      ov.insert(ov.end(), cl.overrides.begin(), cl.overrides.end());
      return config::Scene::load(schema, cl.scene_path, ov);
    };
    for (const std::string& ov : cl.overrides)
      for (const std::string own : {"setup.nx", "dust.method"})
        if (ov.rfind(own + "=", 0) == 0)
          throw config::ConfigError("command line: '" + ov + "': the study sets " + own +
                                    " itself (N = 32 ... 1024 per wavelength; two_fluid, one_fluid, tva)");
    // every scene is loaded and configured before the first run and the first file: a typo in a
    // key=value or the scene file stops the study here, with nothing written
    std::vector<config::Scene> scenes;  // in the order of the runs below
    for (const char* method : methods)
      for (int nx : sizes) {
        scenes.push_back(scene_of(method, nx));
        spec.configure(scenes.back());
      }
    app::make_output_folder(out);

    std::ostringstream ke;
    ke << "# dusty wave, K = 100, dust-to-gas 1: perturbation kinetic energy per wavelength\n"
          "method,N,t,ekin,ekin_exact\n"
       << std::setprecision(10);
    std::ostringstream table;
    table << "method,N,L2_v_gas_over_A,L2_v_dust_over_A,E_over_E_exact,wall_s,particle_updates_per_s\n";
    std::ostringstream md;
    md << "| method | N / wavelength | L2(v_gas)/A | L2(v_dust)/A | E/E_exact at t_end | wall (s) | particle updates/s |\n"
          "|---|---|---|---|---|---|---|\n";
    std::size_t next = 0;
    for (const char* method : methods) {
      for (int nx : sizes) {
        running = std::string(method) + " at N = " + std::to_string(nx);
        const config::Scene& sc = scenes[next++];
        auto s = make_solver(spec.configure(sc), ex);
        spec.setup(*s, sc);
        s->initialise();
        s->check_finite();
        const exact::DustyWaveSolution exsol = exact::solve_dustywave(problems::dustywave_exact(sc));
        const double tmax = sc.get_real("run.tmax");
        const int nsample = 100;
        const auto t0 = std::chrono::steady_clock::now();
        for (int k = 0; k <= nsample; ++k) {
          const double tk = tmax * k / nsample;
          while (s->time() < tk - 1e-12) {
            s->step(tk - s->time());
            s->check_finite();
          }
          const Diagnostics d = s->diagnostics();
          ke << method << "," << nx << "," << s->time() << "," << d.ekin << "," << exsol.kinetic_energy(s->time()).total
             << "\n";
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const problems::DustyWaveNorms e = problems::dustywave_errors(*s, sc);
        const double rate = double(s->particles().size()) * s->nsteps() / wall;
        table << method << "," << nx << "," << e.v_gas << "," << e.v_dust << "," << e.ekin / e.ekin_exact << ","
              << wall << "," << rate << "\n";
        md << "| " << method << " | " << nx << " | " << std::setprecision(3) << e.v_gas << " | " << e.v_dust << " | "
           << e.ekin / e.ekin_exact << " | " << wall << " | " << rate << " |\n";
        std::cout << method << " N=" << nx << ": L2(v_gas)/A " << e.v_gas << ", E/E_exact " << e.ekin / e.ekin_exact
                  << ", " << wall << " s, " << rate << " particle updates/s\n"
                  << std::flush;
      }
    }
    running.clear();
    // each file whole or not at all (written to a temporary file and renamed)
    app::write_text(out + "/resolution_ke.csv", ke.str());
    app::write_text(out + "/resolution_table.csv", table.str());
    app::write_text(out + "/resolution_table.md", md.str());
    std::cout << "\n" << md.str() << "\nwrote " << out << "/resolution_table.csv, .md and resolution_ke.csv\n";
    const std::string script = app::source_dir() + "/scripts/plot_resolution.py";
    const std::string cmd =
        "/usr/bin/python3 '" + script + "' '" + out + "/resolution_ke.csv' '" + out + "/resolution_ke.png'";
    if (std::filesystem::exists("/usr/bin/python3") && std::system(cmd.c_str()) == 0)
      std::cout << "wrote " << out << "/resolution_ke.png\n";
    return app::kExitOk;
  } catch (const NonFiniteError& e) {
    std::cerr << "mote-dustywave-study: stopped in " << running << ": " << e.what()
              << "; no table is written (the files of an earlier study in " << out << " are kept)\n";
    return app::kExitNonFinite;
  } catch (const DustValidityError& e) {
    std::cerr << "mote-dustywave-study: " << running << " refused before the first step: " << e.what() << "\n";
    return app::kExitRefused;
  } catch (const config::ConfigError& e) {
    std::cerr << "mote-dustywave-study: error: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const io::IoError& e) {
    std::cerr << "mote-dustywave-study: error: " << e.what() << "\n";
    return app::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mote-dustywave-study: error" << (running.empty() ? "" : " in " + running) << ": " << e.what() << "\n";
    return app::kExitError;
  }
}
