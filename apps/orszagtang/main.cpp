// mote-orszagtang: thin app over problems::orszagtang_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::orszagtang_spec(), argc, argv); }
