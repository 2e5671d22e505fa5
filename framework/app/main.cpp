#include "cli.hpp"

int main(int argc, char** argv) { return e2coop::cli::main(argc, argv); }
