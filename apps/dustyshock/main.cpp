// mote-dustyshock: thin app over problems::dustyshock_spec() (set-up, run loop and analysis live there).
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::dustyshock_spec(), argc, argv); }
