#include "gammarl/export/onnx_export.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <onnx/checker.h>
#include <onnx/onnx_pb.h>

#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "gammarl/core/build_info.hpp"

namespace gammarl::exporting {
namespace {

constexpr int64_t kOpset = 13;
constexpr int64_t kIrVersion = 7;  // the IR of opset 13: what older runtimes read

// Builds the graph node by node; every value gets a fresh name.
class GraphWriter {
 public:
  explicit GraphWriter(onnx::GraphProto& graph) : graph_(graph) {}

  std::string fresh(const std::string& stem) { return fmt::format("{}_{}", stem, count_++); }

  template <typename T>
  std::string constant(const std::string& stem, const std::vector<T>& values,
                       const std::vector<int64_t>& dims) {
    onnx::TensorProto* t = graph_.add_initializer();
    const std::string name = fresh(stem);
    t->set_name(name);
    for (int64_t d : dims) t->add_dims(d);
    t->set_data_type(std::is_same_v<T, double> ? onnx::TensorProto::DOUBLE
                                               : onnx::TensorProto::FLOAT);
    // raw_data is little-endian, as this machine's memory.
    t->set_raw_data(std::string(reinterpret_cast<const char*>(values.data()),
                                values.size() * sizeof(T)));
    return name;
  }

  onnx::NodeProto& node(const std::string& op, const std::vector<std::string>& inputs,
                        const std::string& output) {
    onnx::NodeProto* n = graph_.add_node();
    n->set_op_type(op);
    n->set_name(fresh(op));
    for (const auto& in : inputs) n->add_input(in);
    n->add_output(output);
    return *n;
  }

  std::string apply(const std::string& op, const std::vector<std::string>& inputs) {
    const std::string out = fresh(op);
    node(op, inputs, out);
    return out;
  }

  static void attribute(onnx::NodeProto& n, const std::string& name, int64_t value) {
    onnx::AttributeProto* a = n.add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INT);
    a->set_i(value);
  }
  static void attribute(onnx::NodeProto& n, const std::string& name,
                        const std::vector<int64_t>& values) {
    onnx::AttributeProto* a = n.add_attribute();
    a->set_name(name);
    a->set_type(onnx::AttributeProto::INTS);
    for (int64_t v : values) a->add_ints(v);
  }

 private:
  onnx::GraphProto& graph_;
  int count_ = 0;
};

void tensor_type(onnx::ValueInfoProto& value, const std::string& name, int32_t elem_type,
                 const std::vector<int64_t>& dims) {
  value.set_name(name);
  auto* type = value.mutable_type()->mutable_tensor_type();
  type->set_elem_type(elem_type);
  auto* shape = type->mutable_shape();
  shape->add_dim()->set_dim_param("batch");
  for (int64_t d : dims) shape->add_dim()->set_dim_value(d);
}

void metadata(onnx::ModelProto& model, const std::string& key, const std::string& value) {
  onnx::StringStringEntryProto* p = model.add_metadata_props();
  p->set_key(key);
  p->set_value(value);
}

}  // namespace

std::string onnx_model(const PolicyGraph& g) {
  onnx::ModelProto model;
  model.set_ir_version(kIrVersion);
  model.set_producer_name("gammarl");
  model.set_producer_version(git_describe());
  model.set_doc_string(fmt::format("{} policy for {}, from {}: {}", g.algo, g.env, g.source,
                                   output_rule(g.output)));
  onnx::OperatorSetIdProto* opset = model.add_opset_import();
  opset->set_domain("");
  opset->set_version(kOpset);
  metadata(model, "gammarl.algo", g.algo);
  metadata(model, "gammarl.env", g.env);
  metadata(model, "gammarl.checkpoint", g.source);
  metadata(model, "gammarl.observation_space", g.observation_space);
  metadata(model, "gammarl.action_space", g.action_space);
  metadata(model, "gammarl.input_shape", fmt::format("{}", fmt::join(g.input_shape, ",")));
  metadata(model, "gammarl.policy", output_rule(g.output));

  onnx::GraphProto& graph = *model.mutable_graph();
  graph.set_name("gammarl_policy");
  tensor_type(*graph.add_input(), "observation", onnx::TensorProto::FLOAT, g.input_shape);
  GraphWriter w(graph);
  std::string x = "observation";
  if (g.normalize) {
    std::vector<double> std_dev(g.var.size());
    for (size_t j = 0; j < g.var.size(); ++j) std_dev[j] = std::sqrt(g.var[j] + 1e-8);
    auto& to_double = w.node("Cast", {x}, w.fresh("observation_f64"));
    GraphWriter::attribute(to_double, "to", int64_t{onnx::TensorProto::DOUBLE});
    x = to_double.output(0);
    x = w.apply("Sub", {x, w.constant("observation_mean", g.mean, g.input_shape)});
    x = w.apply("Div", {x, w.constant("observation_std", std_dev, g.input_shape)});
    x = w.apply("Clip", {x, w.constant("clip_lo", std::vector<double>{-g.clip}, {}),
                         w.constant("clip_hi", std::vector<double>{g.clip}, {})});
    auto& to_float = w.node("Cast", {x}, w.fresh("normalized"));
    GraphWriter::attribute(to_float, "to", int64_t{onnx::TensorProto::FLOAT});
    x = to_float.output(0);
  }
  const std::string activation = g.activation == "relu" ? "Relu" : "Tanh";
  for (const ConvLayer& c : g.convs) {
    const std::string wt = w.constant("conv_weight", c.weight,
                                      {c.out_channels, c.in_channels, c.kernel, c.kernel});
    const std::string b = w.constant("conv_bias", c.bias, {c.out_channels});
    auto& conv = w.node("Conv", {x, wt, b}, w.fresh("conv"));
    GraphWriter::attribute(conv, "kernel_shape", std::vector<int64_t>{c.kernel, c.kernel});
    GraphWriter::attribute(conv, "strides", std::vector<int64_t>{c.stride, c.stride});
    GraphWriter::attribute(conv, "pads",
                           std::vector<int64_t>{c.padding, c.padding, c.padding, c.padding});
    x = w.apply(activation, {conv.output(0)});
  }
  if (!g.convs.empty()) {
    auto& flatten = w.node("Flatten", {x}, w.fresh("flat"));
    GraphWriter::attribute(flatten, "axis", int64_t{1});
    x = flatten.output(0);
  }
  for (size_t l = 0; l < g.layers.size(); ++l) {
    const DenseLayer& d = g.layers[l];
    auto& gemm = w.node("Gemm", {x, w.constant("weight", d.weight, {d.out, d.in}),
                                 w.constant("bias", d.bias, {d.out})},
                        w.fresh("dense"));
    GraphWriter::attribute(gemm, "transB", int64_t{1});
    x = l + 1 < g.layers.size() ? w.apply(activation, {gemm.output(0)}) : gemm.output(0);
  }
  switch (g.output) {
    case PolicyOutput::argmax: {
      auto& argmax = w.node("ArgMax", {x}, "action");
      GraphWriter::attribute(argmax, "axis", int64_t{1});
      GraphWriter::attribute(argmax, "keepdims", int64_t{0});
      tensor_type(*graph.add_output(), "action", onnx::TensorProto::INT64, {});
      break;
    }
    case PolicyOutput::clip: {
      x = w.apply("Max", {x, w.constant("low", g.low, {g.action_size})});
      w.node("Min", {x, w.constant("high", g.high, {g.action_size})}, "action");
      tensor_type(*graph.add_output(), "action", onnx::TensorProto::FLOAT, {g.action_size});
      break;
    }
    case PolicyOutput::squash: {
      // The order of gammarl's float operations: low + ((0.5 (u + 1)) (high - low)).
      std::vector<float> range(g.low.size());
      for (size_t j = 0; j < range.size(); ++j) range[j] = g.high[j] - g.low[j];
      x = w.apply("Tanh", {x});
      x = w.apply("Add", {x, w.constant("one", std::vector<float>{1.0f}, {})});
      x = w.apply("Mul", {x, w.constant("half", std::vector<float>{0.5f}, {})});
      x = w.apply("Mul", {x, w.constant("range", range, {g.action_size})});
      w.node("Add", {x, w.constant("low", g.low, {g.action_size})}, "action");
      tensor_type(*graph.add_output(), "action", onnx::TensorProto::FLOAT, {g.action_size});
      break;
    }
  }
  try {
    onnx::checker::check_model(model);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("the ONNX model failed ONNX's checker: {}", e.what()));
  }
  return model.SerializeAsString();
}

}  // namespace gammarl::exporting
