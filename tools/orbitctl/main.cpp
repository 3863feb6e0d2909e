// orbitctl: thin entry point; the command line lives in cli.cpp.

#include <iostream>

#include "cli.hpp"

int main(int argc, char** argv) {
  return orbitctl::run_cli(argc, argv, std::cout, std::cerr);
}
