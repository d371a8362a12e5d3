#include "mote/study/study.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "mote/app/dust_auto.hpp"
#include "mote/exact/exact.hpp"
#include "mote/problems/problems.hpp"

namespace mote::study {

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(s);
  while (std::getline(is, cur, sep)) out.push_back(cur);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

// Dusty wave: the larger of the gas and dust velocity L2 errors over the amplitude, each phase
// against its own exact velocity. The one-fluid forms without Delta v (tva, heavy) give both
// phases the barycentric v, so they are measured as v against each exact phase velocity; the full
// one fluid reconstructs v_g = v - eps Delta v and v_d = v + (1 - eps) Delta v.
double dustywave_error(const Solver& solver, const config::Scene& sc) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const exact::DustyWaveSolution ex = exact::solve_dustywave(problems::dustywave_exact(sc));
  const double t = s.time(), A = sc.get_real("setup.amplitude");
  const bool two = s.dust().two_fluid(), full = s.dust().full_one_fluid();
  double eg = 0, ed = 0, ng = 0, nd = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double x = ps.data(f.x, 0)[i], v = ps.data(f.v, 0)[i];
    const exact::DustyWaveState w = ex.sample(x, t);
    double vg = v, vd = v;
    bool has_g = true, has_d = true;
    if (two) {
      has_g = ps.itype[i] == 1;
      has_d = !has_g;
    } else if (full) {
      const double eps = ps.data(f.eps)[i], dv = ps.data(f.deltav, 0)[i];
      vg = v - eps * dv;
      vd = v + (1 - eps) * dv;
    }
    if (has_g) {
      eg += (vg - w.v_g) * (vg - w.v_g);
      ng += 1;
    }
    if (has_d) {
      ed += (vd - w.v_d) * (vd - w.v_d);
      nd += 1;
    }
  }
  return std::max(std::sqrt(eg / ng), std::sqrt(ed / nd)) / A;
}

double dustyshock_error(const Solver& s, const config::Scene& sc) {
  const problems::DustyShockNorms e = problems::dustyshock_errors(s, sc);
  return std::max({e.rho_gas, e.v_gas, e.rho_dust, e.v_dust});
}

double dustydiffuse_error(const Solver& s, const config::Scene& sc) { return problems::dustydiffuse_errors(s, sc).l1_rho; }

// Dust settling column: the cumulative dust mass fraction below z at 41 heights in [-2.5 H, 2.5 H]
// (the same for every method: dust particles, or m eps of mixture particles), smooth where a
// histogram of a few particles per bin would not be.
std::vector<double> dustysettle_profile(const Solver& solver, const config::Scene& sc) {
  const Solver& s = solver;
  const ParticleSet& ps = s.particles();
  const HydroFields& f = s.fields();
  const bool two = s.dust().two_fluid();
  const double H = sc.get_real("hydro.cs");
  std::vector<std::pair<double, double>> zm;  // (z, dust mass)
  double total = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const double m = two ? (ps.itype[i] == 7 ? double(ps.data(f.m)[i]) : 0.0) : double(ps.data(f.m)[i]) * ps.data(f.eps)[i];
    if (m <= 0) continue;
    zm.emplace_back(ps.data(f.x, 0)[i], m);
    total += m;
  }
  std::sort(zm.begin(), zm.end());
  std::vector<double> cdf;
  std::size_t k = 0;
  double below = 0;
  for (int j = 0; j <= 40; ++j) {
    const double z = H * (-2.5 + 5.0 * j / 40);
    while (k < zm.size() && zm[k].first < z) below += zm[k++].second;
    cdf.push_back(below / total);
  }
  return cdf;
}

Study dustywave_study(const std::string& K) {
  Study st;
  st.name = "dustywave_K" + K;
  st.title = "dusty wave (1D, dust-to-gas 1, A = 1e-4), K = " + K;
  st.spec = problems::dustywave_spec();
  st.scene = {"dust.K=" + K};
  st.error_name = "max(L2 v_gas, L2 v_dust) / A at t = 1";
  st.error = dustywave_error;
  st.sizes = {16, 32, 64, 128, 256};
  st.tolerance = 0.05;
  st.max_steps = 200000;
  st.quick_sizes = {16, 32, 64};
  return st;
}

std::vector<Study> make_studies() {
  std::vector<Study> v;
  v.push_back(dustywave_study("0.01"));
  v.push_back(dustywave_study("1"));
  v.push_back(dustywave_study("100"));
  v.push_back(dustywave_study("1000"));
  {
    Study st;
    st.name = "dustyshock_K1000";
    st.title = "dusty shock (1D isothermal, dust-to-gas 1), K = 1000, t = 0.2";
    st.spec = problems::dustyshock_spec();
    st.scene = {"dust.K=1000"};
    st.error_name = "max L1 of rho_g, v_g, rho_d, v_d over |x| <= 0.5";
    st.error = dustyshock_error;
    st.sizes = {100, 200, 400, 800};
    st.tolerance = 0.02;
    st.quick_sizes = {100, 200};
    v.push_back(st);
  }
  {
    Study st;
    st.name = "dustydiffuse";
    st.title = "dust diffusion through fixed particles (3D, tva) against the Barenblatt solution, t = 2";
    st.spec = problems::dustydiffuse_spec();
    st.error_name = "L1 error of eps";
    st.error = dustydiffuse_error;
    st.methods = {"tva", "tva_eps"};
    st.sizes = {12, 16, 24, 32};
    st.tolerance = 2.5e-4;
    st.quick_sizes = {12, 16};
    st.quick_kernels = {"M6"};
    v.push_back(st);
  }
  {
    Study st;
    st.name = "dustysettle";
    st.title = "dust settling in a vertical disc column (1D, Epstein, St = 0.6 at the midplane), t = 1 / Omega";
    st.spec = problems::dustysettle_spec();
    st.scene = {"run.tmax=1"};
    st.error_name = "L1 of the cumulative dust mass below z (41 heights in |z| <= 2.5 H) against a reference run";
    st.profile = dustysettle_profile;
    st.reference = {"two_fluid", "M6", "double", 1600};  // the one fluid fails at this size (h collapses)
    st.sizes = {100, 200, 400, 800};
    st.tolerance = 5e-3;
    st.quick_sizes = {100, 200};
    v.push_back(st);
  }
  return v;
}

// The scene of a run: the study's fixed overrides, then `more` (method, kernel, size), then the
// command line's.
std::vector<std::string> scene_overrides(const Study& study, const std::vector<std::string>& more,
                                         const std::vector<std::string>& extra) {
  std::vector<std::string> ov = study.scene;
  ov.insert(ov.end(), more.begin(), more.end());
  ov.insert(ov.end(), extra.begin(), extra.end());
  return ov;
}

bool same(const Config& a, const Config& b) {
  return a.method == b.method && a.kernel == b.kernel && a.precision == b.precision && a.nx == b.nx;
}

double cost(const Result& r, bool use_cpu) { return use_cpu ? r.cpu_s : r.wall_s; }

std::string clean_note(std::string s) {
  for (char& ch : s)
    if (ch == ',' || ch == '\n' || ch == '\r') ch = ';';
  return s;
}

}  // namespace

std::string Config::label() const { return method + "/" + kernel + "/" + precision + "/" + std::to_string(nx); }

std::vector<std::string> Config::overrides() const {
  std::vector<std::string> ov;
  if (method == "two_fluid") ov = {"dust.method=two_fluid", "dust.drag_integration=explicit"};
  else if (method == "two_fluid_implicit") ov = {"dust.method=two_fluid", "dust.drag_integration=implicit"};
  else if (method == "tva_eps") ov = {"dust.method=tva", "dust.variable=eps"};
  else ov = {"dust.method=" + method};
  ov.push_back("kernel.type=" + kernel);
  ov.push_back("setup.nx=" + std::to_string(nx));
  return ov;
}

Config Config::parse(const std::string& label) {
  const std::vector<std::string> p = split(label, '/');
  if (p.size() != 4) throw std::invalid_argument("configuration '" + label + "': expected method/kernel/precision/nx");
  Config c;
  c.method = p[0];
  c.kernel = p[1];
  c.precision = p[2];
  try {
    c.nx = std::stoi(p[3]);
  } catch (const std::exception&) {
    throw std::invalid_argument("configuration '" + label + "': nx '" + p[3] + "' is not an integer");
  }
  if (c.precision != "double" && c.precision != "float")
    throw std::invalid_argument("configuration '" + label + "': precision must be double or float");
  return c;
}

const std::vector<Study>& shipped_studies() {
  static const std::vector<Study> studies = make_studies();
  return studies;
}

void check_candidates(const Study& study, const std::vector<Config>& cs, const std::vector<std::string>& extra) {
  const config::Schema schema = app::make_schema(study.spec);
  static const std::vector<std::string> methods = {"heavy",     "tva",       "tva_eps",
                                                   "one_fluid", "two_fluid", "two_fluid_implicit"};
  for (const Config& c : cs) {
    if (std::find(methods.begin(), methods.end(), c.method) == methods.end()) {
      std::string list;
      for (std::size_t k = 0; k < methods.size(); ++k)
        list += (k == 0 ? "" : k + 1 == methods.size() ? " or " : ", ") + methods[k];
      throw config::ConfigError("--methods '" + c.method + "': expected " + list);
    }
    if (c.precision != "double" && c.precision != "float")
      throw config::ConfigError("--precision '" + c.precision + "': expected double or float");
    const std::string where = "configuration " + c.label() + " (from --methods, --kernels, --sizes and key=value): ";
    config::Scene scene;
    try {
      scene = config::Scene::load(schema, "", scene_overrides(study, c.overrides(), extra));
    } catch (const config::ConfigError& e) {
      throw config::ConfigError(where + e.what());
    }
    // the problem's configure() refuses what the keys allow but it cannot run: a method it does not
    // offer, or one the keys rule out (the one fluid with K = 0), is that candidate's "unavailable";
    // a refusal whatever the method (visc.alpha_min above alpha_max) is the command line's
    try {
      study.spec.configure(scene);
    } catch (const config::ConfigError& e) {
      bool another = false;
      for (const char* m : {"two_fluid", "one_fluid", "tva", "heavy"}) {
        try {
          study.spec.configure(scene.with({std::string("dust.method=") + m}));
          another = true;
          break;
        } catch (const config::ConfigError&) {
        }
      }
      if (!another) throw config::ConfigError(where + e.what());
    }
  }
}

const Study& find_study(const std::string& name) {
  std::string names;
  for (const Study& s : shipped_studies()) {
    if (s.name == name) return s;
    names += (names.empty() ? "" : ", ") + s.name;
  }
  throw std::invalid_argument("unknown study '" + name + "' (shipped: " + names + ")");
}

std::string build_precision() { return sizeof(Real) == sizeof(float) ? "float" : "double"; }

Result run_config(const Study& study, const Config& c, const ExecutionSpace& ex, const std::vector<std::string>& extra,
                  int repeats) {
  Result best;
  best.config = c;
  if (c.precision != build_precision()) {
    best.status = "unavailable";
    best.note = "needs a " + c.precision + " build";
    return best;
  }
  const std::vector<std::string> ov = scene_overrides(study, c.overrides(), extra);
  // short runs are repeated (at least `repeats` times, and until 0.5 s have been spent, at most
  // 7 times) and the fastest kept, so that ms-scale 1D runs give a usable cost
  double spent = 0;
  for (int rep = 0; rep < std::max(1, repeats) || (spent < 0.5 && rep < 7); ++rep) {
    Result r;
    r.config = c;
    try {
      const config::Schema schema = app::make_schema(study.spec);
      const config::Scene scene = config::Scene::load(schema, "", ov);
      auto s = make_solver(study.spec.configure(scene), ex);
      study.spec.setup(*s, scene);
      s->initialise();
      const double tmax = scene.get_real("run.tmax");
      const double est = tmax / s->dt();
      if (!(est <= double(study.max_steps))) {
        std::ostringstream os;
        os.precision(3);
        os << "not run: about " << est << " steps (first dt " << s->dt() << "); the study's limit is "
           << study.max_steps;
        r.status = "skipped";
        r.note = os.str();
        return r;
      }
      const double eps = 1e-12 * std::max(1.0, tmax);
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = cpu_seconds();
      while (s->time() < tmax - eps) {
        s->step(tmax - s->time());
        s->check_finite();
        if (s->nsteps() > 2 * study.max_steps) {
          r.status = "skipped";
          r.note = "stopped after " + std::to_string(s->nsteps()) + " steps at t = " + std::to_string(s->time());
          return r;
        }
      }
      r.cpu_s = cpu_seconds() - c0;
      r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      r.npart = static_cast<long long>(s->particles().size());
      r.nsteps = s->nsteps();
      r.updates_per_s = r.wall_s > 0 ? double(r.npart) * double(r.nsteps) / r.wall_s : 0;
      if (study.error) {
        r.error = study.error(*s, scene);
      } else {
        if (study.reference_profile.empty()) throw std::runtime_error("the study's reference run has not been made");
        const std::vector<double> p = study.profile(*s, scene);
        double num = 0, den = 0;
        for (std::size_t k = 0; k < p.size() && k < study.reference_profile.size(); ++k) {
          num += std::fabs(p[k] - study.reference_profile[k]);
          den += std::fabs(study.reference_profile[k]);
        }
        r.error = den > 0 ? num / den : std::numeric_limits<double>::quiet_NaN();
      }
      if (!std::isfinite(r.error)) {
        r.status = "failed";
        r.note = "non-finite error";
      }
    } catch (const DustValidityError& e) {
      r.status = "refused";
      r.note = e.what();
    } catch (const config::ConfigError& e) {
      r.status = "unavailable";
      r.note = e.what();
    } catch (const std::exception& e) {
      r.status = "failed";
      r.note = e.what();
    }
    r.note = clean_note(r.note);
    if (!r.ok()) return r;
    spent += r.wall_s;
    const double cpu = rep == 0 ? r.cpu_s : std::min(best.cpu_s, r.cpu_s);  // fastest of each
    if (rep == 0 || r.wall_s < best.wall_s) best = r;
    best.cpu_s = cpu;
  }
  return best;
}

bool keep_fastest(Result& r, const Result& again) {
  if (again.status != r.status || again.nsteps != r.nsteps || again.npart != r.npart ||
      !(again.error == r.error)) {
    std::ostringstream os;
    os.precision(17);
    os << "not reproducible: a rerun gave " << again.status << " (error " << again.error << ", " << again.nsteps
       << " steps" << (again.ok() ? "" : ": " + again.note) << "), the first run " << r.status << " (error "
       << r.error << ", " << r.nsteps << " steps)";
    r.status = "failed";
    r.note = os.str();
    return false;
  }
  if (again.wall_s < r.wall_s) {
    r.wall_s = again.wall_s;
    r.updates_per_s = again.updates_per_s;
  }
  r.cpu_s = std::min(r.cpu_s, again.cpu_s);
  return true;
}

std::vector<Result> run_rounds(const Study& study, const std::vector<Config>& cs, const ExecutionSpace& ex,
                               const std::vector<std::string>& extra, int repeats, int rounds) {
  std::vector<Result> rs;
  rs.reserve(cs.size());
  for (const Config& c : cs) rs.push_back(run_config(study, c, ex, extra, repeats));
  for (int round = 1; round < rounds; ++round)
    for (std::size_t k = 0; k < cs.size(); ++k)
      if (rs[k].ok()) keep_fastest(rs[k], run_config(study, cs[k], ex, extra, repeats));
  return rs;
}

std::vector<double> make_reference(const Study& study, const ExecutionSpace& ex, const std::vector<std::string>& extra) {
  if (!study.profile) return {};
  const std::vector<std::string> ov = scene_overrides(study, study.reference.overrides(), extra);
  try {
    const app::InMemoryRun run = app::run_in_memory(study.spec, ov, ex);
    return study.profile(*run.solver, run.scene);
  } catch (const std::exception& e) {
    throw std::runtime_error("the reference run " + study.reference.label() + " of " + study.name + " failed: " + e.what());
  }
}

void mark_pareto(std::vector<Result>& results, bool use_cpu) {
  for (Result& a : results) {
    a.pareto = false;
    if (!a.ok()) continue;
    bool dominated = false;
    for (const Result& b : results) {
      if (&a == &b || !b.ok()) continue;
      const bool no_worse = cost(b, use_cpu) <= cost(a, use_cpu) && b.error <= a.error;
      const bool better = cost(b, use_cpu) < cost(a, use_cpu) || b.error < a.error;
      if (no_worse && better) {
        dominated = true;
        break;
      }
    }
    a.pareto = !dominated;
  }
}

int cheapest_meeting(const std::vector<Result>& results, double tol, bool use_cpu) {
  int best = -1;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    if (!r.ok() || !(r.error <= tol)) continue;
    if (best < 0 || cost(r, use_cpu) < cost(results[best], use_cpu)) best = static_cast<int>(k);
  }
  return best;
}

std::string auto_method(const Study& study, int nx, const std::string& kernel, const ExecutionSpace& ex,
                        const std::vector<std::string>& extra, std::string* report) {
  std::vector<std::string> ov =
      scene_overrides(study, {"kernel.type=" + kernel, "setup.nx=" + std::to_string(nx)}, extra);
  ov.push_back("dust.method=auto");
  try {
    const config::Schema schema = app::make_schema(study.spec);
    const config::Scene scene = config::Scene::load(schema, "", ov);
    const app::DustChoice c = app::choose_dust_method(study.spec, scene, ex);
    if (report) *report = c.report();
    if (c.method == "two_fluid") return c.drag_integration == "implicit" ? "two_fluid_implicit" : "two_fluid";
    if (c.method == "tva" && scene.get_string("dust.variable") == "eps") return "tva_eps";
    return c.method;
  } catch (const std::exception& e) {
    if (report) *report = e.what();
    return "";
  }
}

AutoPoint locate_auto(const Study& study, const std::vector<Result>& results, int nx, const std::string& kernel,
                      const std::string& precision, const ExecutionSpace& ex, const std::vector<std::string>& extra,
                      bool use_cpu) {
  AutoPoint p;
  p.nx = nx;
  p.method = auto_method(study, nx, kernel, ex, extra, &p.report);
  if (p.method.empty()) return p;
  Config want{p.method, kernel, precision, nx};
  for (std::size_t k = 0; k < results.size(); ++k)
    if (same(results[k].config, want) && results[k].ok()) p.result = static_cast<int>(k);
  if (p.result < 0) return p;
  const Result& a = results[p.result];
  auto cheaper = [&](int k, int than) { return than < 0 || cost(results[k], use_cpu) < cost(results[than], use_cpu); };
  for (std::size_t k = 0; k < results.size(); ++k) {
    const Result& r = results[k];
    if (!r.ok() || r.error > a.error) continue;
    if (cheaper(int(k), p.best_any)) p.best_any = static_cast<int>(k);
    // auto chooses the dust method only: kernel, precision and the tva variable stay the scene's
    const bool choice = r.config.kernel == kernel && r.config.precision == precision &&
                        (r.config.method == "tva_eps") == (p.method == "tva_eps");
    if (choice && cheaper(int(k), p.best)) p.best = static_cast<int>(k);
  }
  p.ratio = cost(a, use_cpu) / cost(results[p.best], use_cpu);
  p.ratio_any = cost(a, use_cpu) / cost(results[p.best_any], use_cpu);
  return p;
}

std::string cache_key(const Study& study, const Config& c, const std::vector<std::string>& extra,
                      const std::string& binary) {
  std::string scene;
  for (const auto& s : study.scene) scene += s + ";";
  for (const auto& s : extra) scene += s + ";";
  scene += "max_steps=" + std::to_string(study.max_steps);
  struct stat st {};
  std::string id = binary;
  if (stat(binary.c_str(), &st) == 0) id += ":" + std::to_string(st.st_size) + ":" + std::to_string(st.st_mtime);
  std::ostringstream os;
  os << study.name << "|" << c.label() << "|" << std::hex << std::hash<std::string>{}(scene) << "|"
     << std::hash<std::string>{}(id);
  return os.str();
}

std::string result_to_line(const Result& r) {
  std::ostringstream os;
  os << std::setprecision(10) << r.status << "," << r.error << "," << r.wall_s << "," << r.cpu_s << "," << r.npart
     << "," << r.nsteps << "," << r.updates_per_s << "," << clean_note(r.note);
  return os.str();
}

bool result_from_line(const std::string& line, Result& r) {
  const std::vector<std::string> p = split(line, ',');
  if (p.size() != 8) return false;
  try {
    r.status = p[0];
    r.error = std::stod(p[1]);
    r.wall_s = std::stod(p[2]);
    r.cpu_s = std::stod(p[3]);
    r.npart = std::stoll(p[4]);
    r.nsteps = std::stoll(p[5]);
    r.updates_per_s = std::stod(p[6]);
    r.note = p[7];
  } catch (const std::exception&) {
    return false;
  }
  return r.status == "ok" || r.status == "refused" || r.status == "skipped" || r.status == "failed" ||
         r.status == "unavailable";
}

}  // namespace mote::study
