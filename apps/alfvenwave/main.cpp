// mote-alfvenwave: thin app over problems::alfvenwave_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::alfvenwave_spec(), argc, argv); }
