// mote-sod: thin app over problems::sod_spec() (set-up, run loop and analysis live there).
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::sod_spec(), argc, argv); }
