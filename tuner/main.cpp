// smctune executable: everything lives in the tested library (tuner/cli.cpp).
#include "tuner/cli.hpp"

int main(int argc, char** argv) { return smctune::SmctuneMain(argc, argv); }
