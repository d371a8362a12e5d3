// mote-soundwave: thin app over problems::soundwave_spec() (set-up, run loop and analysis live there).
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::soundwave_spec(), argc, argv); }
