// mote-dustydisc: thin app over problems::dustydisc_spec() (set-up, run loop and analysis live there).
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::dustydisc_spec(), argc, argv); }
