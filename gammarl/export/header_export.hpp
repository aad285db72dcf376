#pragma once
// A policy graph as one self-contained C++17 header (`gammarl export --format header`,
// docs/export.md): the weights as arrays and act(), with no allocation and no dependency
// beyond <cmath>.
#include <string>

#include "gammarl/export/policy_graph.hpp"

namespace gammarl::exporting {

// Everything inside `namespace_name`.
std::string header_text(const PolicyGraph& graph, const std::string& namespace_name);

}  // namespace gammarl::exporting
