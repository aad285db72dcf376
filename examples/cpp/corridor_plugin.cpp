// The corridor as a plug-in for the gammarl command line:
//
//   gammarl --plugin ./libcorridor_plugin.so envs corridor
//   gammarl train --plugin ./libcorridor_plugin.so --config corridor.toml --out runs/corridor
#include <gammarl/core/plugin.hpp>

#include <memory>

#include "corridor.hpp"

GAMMARL_PLUGIN(registrar) {
  registrar.add({"corridor", "a corridor of cells: walk right to the end (an example plug-in)",
                 [](const gammarl::Options& options) {
                   return std::make_unique<corridor::Corridor>(corridor::Config::from_options(options));
                 }});
}
