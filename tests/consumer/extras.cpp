// The optional installed libraries, compiled in when the package carries them: calls that pull
// their objects (and so HDF5 and toml++) into the link.
#include <cstdio>
#include <exception>
#include <string>

#ifdef MOTE_CONSUMER_HAVE_CONFIG
#include "mote/config/cli.hpp"
#endif
#ifdef MOTE_CONSUMER_HAVE_IO
#include "mote/io/hdf5.hpp"
#endif

int run_extras() {
  int failures = 0;
#ifdef MOTE_CONSUMER_HAVE_CONFIG
  {
    const char* argv[] = {"consumer", "--out", "somewhere", "gamma=1.4"};
    const mote::config::CommandLine cl = mote::config::parse_command_line(4, argv);
    const bool ok = cl.out_dir == "somewhere" && cl.overrides.size() == 1;
    std::printf("%s: mote::config parses a command line\n", ok ? "ok  " : "FAIL");
    if (!ok) ++failures;
  }
#endif
#ifdef MOTE_CONSUMER_HAVE_IO
  {
    // Reading a file that does not exist must throw (and goes through HDF5).
    bool threw = false;
    try {
      (void)mote::io::read_hdf5("/nonexistent/mote_consumer_missing.h5");
    } catch (const std::exception&) {
      threw = true;
    }
    std::printf("%s: mote::io reports a missing HDF5 file\n", threw ? "ok  " : "FAIL");
    if (!threw) ++failures;
  }
#endif
  return failures;
}
