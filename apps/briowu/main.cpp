// mote-briowu: thin app over problems::briowu_spec().
#include "mote/problems/problems.hpp"

int main(int argc, char** argv) { return mote::app::run_app(mote::problems::briowu_spec(), argc, argv); }
