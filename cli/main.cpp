// smctune executable: everything lives in the tested library (cli/cli.cpp).
#include "cli/cli.hpp"

int main(int argc, char** argv) { return smctune::SmctuneMain(argc, argv); }
