// mote-mhdwave: thin app over problems::mhdwave_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::mhdwave_spec(), argc, argv); }
