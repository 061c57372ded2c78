// swarmcare-simulator: the world simulator service; see `swarmcare-simulator --help` and
// swarmcare/simulator/app.h.
#include <iostream>

#include "swarmcare/simulator/app.h"

int main(int argc, char** argv) {
  return swarmcare::simulator::RunSimulatorApp(argc, argv, std::cout, std::cerr);
}
