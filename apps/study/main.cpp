// mote-study: the speed/accuracy trade of one scene, measured. Runs every candidate configuration
// (dust method x kernel x precision x resolution), writes the table (CSV, Markdown) and a PNG of
// error against wall time with the Pareto front, names the cheapest configuration meeting the
// tolerance and where dust.method = auto lands. Results are cached in OUT/cache.csv.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "mote/study/study.hpp"

namespace {

using namespace mote;
using namespace mote::study;

const char* kUsage =
    "usage: mote-study STUDY [options] [key=value ...]\n"
    "  STUDY               one of the shipped studies (--list shows them)\n"
    "  --tol X             error tolerance (default: the study's)\n"
    "  --quick             fewer resolutions and kernels (the test suite's version)\n"
    "  --methods a,b       dust methods (heavy, tva, tva_eps, one_fluid, two_fluid, two_fluid_implicit)\n"
    "  --kernels a,b       kernels (M4, M5, M6, WendlandC2, WendlandC4, WendlandC6)\n"
    "  --sizes a,b         resolutions (the scene's setup.nx)\n"
    "  --precision a,b     double, float (float runs in a float build, made on first use)\n"
    "  --rounds N          measure in N interleaved rounds over the configurations, keeping each\n"
    "                      one's fastest (default 3; cached results keep their measurement)\n"
    "  --fresh             ignore the cache\n"
    "  --out DIR           output folder (default out/study/STUDY)\n"
    "  --backend B, --threads N   execution space of the runs (default openmp, all cores)\n"
    "  key=value           further scene overrides, applied to every candidate\n"
    "  --list              the shipped studies\n";

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream is(s);
  std::string item;
  while (std::getline(is, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string self_path() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("mote-study") : p.string();
}

// The reference profile file: its cache key on the first line, then the values comma-separated.
// Returns the key ("" when the file is missing) and fills values.
std::string read_reference(const std::string& path, std::vector<double>& values) {
  std::ifstream is(path);
  std::string key, item;
  std::getline(is, key);
  values.clear();
  while (std::getline(is, item, ',')) values.push_back(std::stod(item));
  return key;
}

void write_reference(const std::string& path, const std::string& key, const std::vector<double>& values) {
  {
    std::ofstream os(path + ".tmp");
    os << key << "\n" << std::setprecision(17);
    for (std::size_t k = 0; k < values.size(); ++k) os << (k ? "," : "") << values[k];
    if (!os) throw std::runtime_error("cannot write '" + path + "'");
  }
  std::filesystem::rename(path + ".tmp", path);
}

// The float twin of this binary: configured and built on first use in MOTE_BINARY_DIR/float.
std::string float_twin(std::string& why) {
  const std::string dir = std::string(MOTE_BINARY_DIR) + "/float";
  const std::string exe = dir + "/apps/mote-study";
  const std::string log = dir + "-build.log";
  std::cout << "float candidates: building the float twin in " << dir << " (log " << log << ") ..." << std::flush;
  // configured every time (cheap once configured), so that a folder configured by an older
  // version gets these options too; the device backend is double precision, so it is off
  std::string cmd = "cmake -S " + quote(MOTE_SOURCE_DIR) + " -B " + quote(dir) +
                    " -DCMAKE_BUILD_TYPE=Release -DMOTE_USE_FLOAT=ON -DMOTE_BUILD_TESTS=OFF -DMOTE_BUILD_BENCH=OFF"
                    " -DMOTE_ENABLE_CUDA_CHECK=OFF -DMOTE_ENABLE_CUDA=OFF -DMOTE_ENABLE_HIP=OFF"
                    " -DMOTE_DEVICE_EMULATION=OFF > " + quote(log) + " 2>&1 && ";
  cmd += "cmake --build " + quote(dir) + " --target mote-study -j " + std::to_string(std::max(1L, sysconf(_SC_NPROCESSORS_ONLN))) +
         " >> " + quote(log) + " 2>&1";
  if (std::system(cmd.c_str()) != 0 || !std::filesystem::exists(exe)) {
    why = "the float build failed (see " + log + ")";
    std::cout << " failed\n";
    return "";
  }
  std::cout << " done\n";
  return exe;
}

// Runs one float candidate in the twin's --worker mode.
Result run_float(const std::string& exe, const Study& st, const Config& c, const std::string& backend, int threads,
                 const std::vector<std::string>& extra, const std::string& reference_file) {
  std::string cmd = quote(exe) + " --worker " + quote(st.name) + " " + quote(c.label()) + " --backend " +
                    quote(backend) + " --threads " + std::to_string(threads);
  if (!reference_file.empty()) cmd += " --reference " + quote(reference_file);
  for (const auto& e : extra) cmd += " " + quote(e);
  Result r;
  r.config = c;
  r.status = "failed";
  r.note = "float worker gave no result";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (fgets(buf, sizeof buf, p)) {
    std::string line(buf);
    while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
    if (line.rfind("RESULT ", 0) == 0) {
      Result q;
      q.config = c;
      if (result_from_line(line.substr(7), q)) r = q;
    }
  }
  pclose(p);
  return r;
}

std::string fmt(double v, int prec = 3) {
  std::ostringstream os;
  os << std::setprecision(prec) << v;
  return os.str();
}

int worker(int argc, char** argv) {
  // mote-study --worker STUDY LABEL [--backend B] [--threads N] [key=value ...]
  if (argc < 4) {
    std::cerr << "mote-study --worker: needs STUDY and a configuration label\n";
    return 2;
  }
  Study st = find_study(argv[2]);
  const Config c = Config::parse(argv[3]);
  std::string backend = "openmp";
  int threads = 0;
  std::vector<std::string> extra;
  for (int k = 4; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--reference" && k + 1 < argc) read_reference(argv[++k], st.reference_profile);
    else if (a == "--backend" && k + 1 < argc) backend = argv[++k];
    else if (a == "--threads" && k + 1 < argc) threads = std::stoi(argv[++k]);
    else extra.push_back(a);
  }
  const ExecutionSpace ex = ExecutionSpace::create(parse_backend(backend), threads);
  std::cout.setstate(std::ios::failbit);  // the solver's own messages stay out of the result line
  const Result r = run_config(st, c, ex, extra);
  std::cout.clear();
  std::cout << "RESULT " << result_to_line(r) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::string(argv[1]) == "--worker") {
    try {
      return worker(argc, argv);
    } catch (const std::exception& e) {
      std::cerr << "mote-study --worker: error: " << e.what() << "\n";
      return 2;
    }
  }
  std::string name, out, backend = "openmp";
  int threads = 0, rounds = 3;
  double tol = -1;
  bool quick = false, fresh = false;
  std::vector<std::string> methods, kernels, precisions, extra;
  std::vector<int> sizes;
  try {
    for (int k = 1; k < argc; ++k) {
      const std::string a = argv[k];
      auto value = [&]() -> std::string {
        if (k + 1 >= argc) throw std::invalid_argument("option " + a + " needs a value");
        return argv[++k];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      } else if (a == "--list") {
        for (const Study& s : shipped_studies()) std::cout << std::left << std::setw(18) << s.name << s.title << "\n";
        return 0;
      } else if (a == "--tol") tol = config::option_positive_real(a, value());
      else if (a == "--quick") quick = true;
      else if (a == "--fresh") fresh = true;
      else if (a == "--rounds") rounds = int(config::option_whole_number(a, value(), 1));
      else if (a == "--methods") methods = split_list(value());
      else if (a == "--kernels") kernels = split_list(value());
      else if (a == "--sizes") {
        for (const std::string& v : split_list(value())) sizes.push_back(int(config::option_whole_number(a, v, 1)));
      }
      else if (a == "--precision") precisions = split_list(value());
      else if (a == "--out") out = value();
      else if (a == "--backend") backend = value();
      else if (a == "--threads") threads = int(config::option_whole_number(a, value(), 1));
      else if (a.find('=') != std::string::npos && a.rfind("--", 0) != 0) extra.push_back(a);
      else if (a.rfind("--", 0) == 0) throw std::invalid_argument("unknown option " + a);
      else if (name.empty()) name = a;
      else throw std::invalid_argument("a second study name '" + a + "'");
    }
    if (name.empty()) throw std::invalid_argument("no study named (--list shows them)");
  } catch (const std::exception& e) {
    std::cerr << "mote-study: error: " << e.what() << "\n" << kUsage;
    return 2;
  }

  try {
    Study st = find_study(name);
    if (tol < 0) tol = st.tolerance;
    if (methods.empty()) methods = st.methods;
    if (kernels.empty()) kernels = quick ? st.quick_kernels : st.kernels;
    if (precisions.empty()) precisions = quick ? std::vector<std::string>{"double"} : st.precisions;
    if (sizes.empty()) sizes = quick ? st.quick_sizes : st.sizes;
    if (out.empty()) out = "out/study/" + st.name;
    std::string default_kernel = st.spec.defaults.kernel;
    for (const auto& e : extra)
      if (e.rfind("kernel.type=", 0) == 0) default_kernel = e.substr(12);

    std::vector<Config> cands;
    for (const auto& p : precisions)
      for (const auto& m : methods)
        for (const auto& k : kernels)
          for (int nx : sizes) cands.push_back({m, k, p, nx});
    // a typo in a method, kernel or key is refused here, before any run or file, instead of
    // filling the table with "unavailable"
    check_candidates(st, cands, extra);
    const ExecutionSpace ex = ExecutionSpace::create(parse_backend(backend), threads);
    app::make_output_folder(out);

    std::string twin, twin_why;
    const bool need_float = std::find(precisions.begin(), precisions.end(), "float") != precisions.end() &&
                            build_precision() == "double";
    if (need_float) twin = float_twin(twin_why);

    // cache: key -> result line
    const std::string cache_path = out + "/cache.csv";
    std::map<std::string, std::string> cache;
    if (!fresh) {
      std::ifstream is(cache_path);
      std::string line;
      while (std::getline(is, line)) {
        const auto sep = line.find(',');
        if (sep != std::string::npos) cache[line.substr(0, sep)] = line.substr(sep + 1);
      }
    }
    std::ofstream cache_out(cache_path, fresh ? std::ios::trunc : std::ios::app);

    const std::string self = self_path();
    // a scene without an exact solution: the reference run first (cached like the candidates)
    std::string reference_file;
    if (st.profile) {
      reference_file = out + "/reference.csv";
      const std::string key = cache_key(st, st.reference, extra, self) + "|reference";
      if (!fresh && read_reference(reference_file, st.reference_profile) == key) {
        std::cout << "reference " << st.reference.label() << ": from " << reference_file << "\n";
      } else {
        std::cout << "reference " << st.reference.label() << ": running ..." << std::flush;
        std::streambuf* old = std::cout.rdbuf(nullptr);
        st.reference_profile = make_reference(st, ex, extra);
        std::cout.rdbuf(old);
        write_reference(reference_file, key, st.reference_profile);
        std::cout << " done\n";
      }
    }

    std::cout << "mote-study " << st.name << ": " << st.title << "\n  error: " << st.error_name << ", tolerance "
              << tol << "; " << cands.size() << " configurations on " << backend_name(ex.backend()) << " x"
              << ex.concurrency() << "\n";
    // one measurement of a configuration, in this process or in the float twin
    auto measure = [&](const Config& c) {
      Result r;
      r.config = c;
      if (c.precision != build_precision()) {
        if (twin.empty()) {
          r.status = "unavailable";
          r.note = twin_why;
        } else {
          r = run_float(twin, st, c, backend, ex.concurrency(), extra, reference_file);
        }
      } else {
        std::streambuf* old = std::cout.rdbuf(nullptr);  // keep the solver's warnings off the progress lines
        r = run_config(st, c, ex, extra);
        std::cout.rdbuf(old);
      }
      r.config = c;
      return r;
    };
    std::vector<Result> results;
    std::vector<std::string> keys;
    std::vector<bool> measured;  // run now (not from the cache) and ok: measured again in later rounds
    int k = 0, cached = 0;
    for (const Config& c : cands) {
      ++k;
      const bool is_float = c.precision != build_precision();
      const std::string key = cache_key(st, c, extra, is_float ? twin : self) + "|" + backend + "x" +
                              std::to_string(ex.concurrency());
      Result r;
      r.config = c;
      bool hit = false;
      if (auto it = cache.find(key); it != cache.end() && result_from_line(it->second, r)) {
        hit = true;
        ++cached;
        r.config = c;
      } else {
        r = measure(c);
      }
      keys.push_back(key);
      measured.push_back(!hit && r.ok());
      if (!hit && r.status != "unavailable") cache_out << key << "," << result_to_line(r) << std::endl;
      std::cout << "[" << std::setw(3) << k << "/" << cands.size() << "] " << std::left << std::setw(34) << c.label()
                << std::right;
      if (r.ok())
        std::cout << " error " << std::setw(9) << fmt(r.error) << "  " << std::setw(8) << fmt(r.wall_s) << " s  "
                  << std::setw(9) << fmt(r.updates_per_s) << " upd/s";
      else
        std::cout << " " << r.status << ": " << r.note.substr(0, 110);
      std::cout << (hit ? "  (cached)" : "") << "\n" << std::flush;
      results.push_back(r);
    }
    // later rounds: the configurations run now, again in the same order, each keeping its fastest;
    // the cache gets the final line (a later line of a key replaces an earlier one)
    const int again = int(std::count(measured.begin(), measured.end(), true));
    std::vector<std::vector<double>> round_wall(again > 0 ? rounds : 1, std::vector<double>(cands.size(), 0.0));
    for (std::size_t i = 0; i < cands.size(); ++i) round_wall[0][i] = results[i].wall_s;
    for (int round = 1; round < rounds && again > 0; ++round) {
      std::cout << "round " << round + 1 << " of " << rounds << ": " << again << " configuration"
                << (again == 1 ? "" : "s") << " again ..." << std::flush;
      const auto t0 = std::chrono::steady_clock::now();
      std::string trouble;
      for (std::size_t i = 0; i < cands.size(); ++i) {
        if (!measured[i] || !results[i].ok()) continue;
        const Result r = measure(cands[i]);
        round_wall[round][i] = r.wall_s;
        if (!keep_fastest(results[i], r)) trouble += "  " + cands[i].label() + ": " + results[i].note + "\n";
        if (round + 1 == rounds || !results[i].ok())
          cache_out << keys[i] << "," << result_to_line(results[i]) << std::endl;
      }
      std::cout << " " << fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) << " s\n"
                << trouble << std::flush;
    }
    // the rounds' summed step times over the configurations measured in every round. A slow spell
    // within one round is undone by the others (each configuration keeps its fastest); when no two
    // rounds agree on the machine's speed, a spell may have covered a configuration in every round,
    // which the summary says
    std::string drift;
    if (again > 0 && rounds > 1) {
      std::vector<double> sums(rounds, 0.0);
      for (std::size_t i = 0; i < cands.size(); ++i)
        if (measured[i] && results[i].ok())
          for (int round = 0; round < rounds; ++round) sums[round] += round_wall[round][i];
      std::string list;
      for (double v : sums) list += (list.empty() ? "" : ", ") + fmt(v);
      std::cout << "the rounds' summed step times: " << list << " s\n";
      std::vector<double> sorted = sums;
      std::sort(sorted.begin(), sorted.end());
      if (sorted[0] > 0 && sorted[1] > 1.2 * sorted[0])
        drift = "costs: no two rounds agree on the machine's speed (summed step times " + list +
                " s; the two fastest differ by " + fmt(sorted[1] / sorted[0]) +
                "x): a slow spell may have covered some configurations in every round and skewed the comparison "
                "of costs; rerun with --fresh, or more --rounds, on a quieter machine\n";
    }
    mark_pareto(results);
    const int best = cheapest_meeting(results, tol);

    // dust.method = auto at each resolution, with the scene's kernel in double
    std::vector<AutoPoint> autos;
    for (int nx : sizes) autos.push_back(locate_auto(st, results, nx, default_kernel, "double", ex, extra));

    // table
    const std::string cost_how = "the fastest of " + std::to_string(rounds) + " interleaved round" +
                                 (rounds == 1 ? "" : "s") + " (a cached result keeps its own)";
    std::ostringstream csv, md;
    csv << "# mote-study " << st.name << ": " << st.title << "\n# error: " << st.error_name << "; tolerance " << tol
        << "\n# cost: seconds of the steps on " << backend_name(ex.backend()) << " x" << ex.concurrency() << ", "
        << cost_how << "\nmethod,kernel,precision,nx,status,error,wall_s,cpu_s,npart,nsteps,updates_per_s,pareto,auto,meets_tol,note\n";
    md << "# " << st.name << ": " << st.title << "\n\nError: " << st.error_name << ". Tolerance " << tol << ". Wall time of the steps on "
       << backend_name(ex.backend()) << " x" << ex.concurrency() << ", " << cost_how << ". ★ Pareto front, A = dust.method auto's choice.\n\n"
       << "| method | kernel | precision | nx | error | wall (s) | particle updates/s | steps | |\n|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t i = 0; i < results.size(); ++i) {
      const Result& r = results[i];
      bool is_auto = false;
      for (const AutoPoint& a : autos) is_auto |= a.result == int(i);
      csv << r.config.method << "," << r.config.kernel << "," << r.config.precision << "," << r.config.nx << ","
          << r.status << "," << std::setprecision(8) << r.error << "," << r.wall_s << "," << r.cpu_s << "," << r.npart
          << "," << r.nsteps << "," << r.updates_per_s << "," << (r.pareto ? 1 : 0) << "," << (is_auto ? 1 : 0) << ","
          << (r.ok() && r.error <= tol ? 1 : 0) << "," << r.note << "\n";
      if (r.ok())
        md << "| " << r.config.method << " | " << r.config.kernel << " | " << r.config.precision << " | " << r.config.nx
           << " | " << fmt(r.error) << " | " << fmt(r.wall_s) << " | " << fmt(r.updates_per_s) << " | " << r.nsteps
           << " | " << (r.pareto ? "★" : "") << (is_auto ? " A" : "") << (int(i) == best ? " cheapest ≤ tol" : "")
           << " |\n";
      else
        md << "| " << r.config.method << " | " << r.config.kernel << " | " << r.config.precision << " | " << r.config.nx
           << " | " << r.status << " | | | | " << r.note.substr(0, 80) << " |\n";
    }
    std::ostringstream summary;
    summary << drift;
    if (best >= 0)
      summary << "cheapest meeting error <= " << tol << ": " << results[best].config.label() << " (error "
              << fmt(results[best].error) << ", " << fmt(results[best].wall_s) << " s)\n";
    else
      summary << "no configuration meets error <= " << tol << "\n";
    summary << "dust.method = auto (kernel " << default_kernel << ", double):\n";
    for (const AutoPoint& a : autos) {
      summary << "  nx = " << a.nx << ": " << (a.method.empty() ? "no choice" : a.method);
      if (a.result >= 0 && a.best >= 0)
        summary << ", error " << fmt(results[a.result].error) << ", " << fmt(results[a.result].wall_s)
                << " s; cheapest at least as accurate among auto's choices: " << results[a.best].config.label()
                << " -> " << fmt(a.ratio) << "x; among all: " << results[a.best_any].config.label() << " -> "
                << fmt(a.ratio_any) << "x" << (results[a.result].pareto ? " (on the front)" : "");
      else if (!a.method.empty())
        summary << " (not among the candidates run)";
      else
        summary << " (" << a.report.substr(0, 160) << ")";
      summary << "\n";
    }
    md << "\n```\n" << summary.str() << "```\n";
    app::write_text(out + "/results.csv", csv.str());
    app::write_text(out + "/results.md", md.str());
    std::cout << "\n" << summary.str() << "(" << cached << " of " << cands.size() << " from the cache)\nwrote " << out
              << "/results.csv, " << out << "/results.md\n";
    const std::string script = std::string(MOTE_SOURCE_DIR) + "/scripts/plot_study.py";
    const std::string cmd = "/usr/bin/python3 " + quote(script) + " " + quote(out + "/results.csv") + " " +
                            quote(out + "/study.png") + " " + quote(fmt(tol, 6));
    if (std::filesystem::exists("/usr/bin/python3") && std::system(cmd.c_str()) == 0)
      std::cout << "wrote " << out << "/study.png\n";
    else
      std::cout << "note: no plot (needs /usr/bin/python3 with matplotlib)\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "mote-study: error: " << e.what() << "\n";
    return 2;
  }
}
