// mote-divblob: thin app over problems::divblob_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::divblob_spec(), argc, argv); }
