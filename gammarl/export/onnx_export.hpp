#pragma once
// A policy graph as an ONNX model (`gammarl export --format onnx`, docs/export.md), written
// with Debian's libonnx (its protobuf messages) and checked with ONNX's own checker.
//
// The model (opset 13): input "observation", float32 (batch, *input_shape); output "action",
// int64 (batch) for a discrete policy (ArgMax), float32 (batch, action_size) for a continuous
// one. The observation normalisation runs in float64 (Cast, Sub, Div, Clip, Cast), as
// gammarl's does. Metadata (metadata_props) names the spaces, the policy and its source.
#include <string>

#include "gammarl/export/policy_graph.hpp"

namespace gammarl::exporting {

// The serialised ModelProto. Throws std::runtime_error if ONNX's checker rejects it.
std::string onnx_model(const PolicyGraph& graph);

}  // namespace gammarl::exporting
