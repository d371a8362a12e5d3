// mote-rotor: thin app over problems::rotor_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::rotor_spec(), argc, argv); }
