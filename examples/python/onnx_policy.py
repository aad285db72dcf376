#!/usr/bin/python3
"""A gammarl policy exported as ONNX (`gammarl export --run DIR --format onnx`), run in a plain
program: the model read with python3-onnx (Debian's; its checker first), its graph evaluated
with numpy, operator by operator, over the operators gammarl writes (docs/export.md). Debian's
onnx 1.12 has no reference evaluator; any ONNX runtime (ONNX Runtime, OpenCV's dnn, TensorRT)
runs the same file.

  examples/python/onnx_policy.py runs/ppo-pendulum-1/policy.onnx 1.0 0.0 0.0
  -> the action for that observation, and the model's metadata

tests/python/test_export.py uses run_onnx to hold the file to gammarl's own actions."""
import sys

import numpy as np
import onnx
from onnx import numpy_helper


def _conv(x, w, b, strides, pads):
    (sy, sx), (py, px) = strides, pads[:2]
    k_h, k_w = w.shape[2], w.shape[3]
    xp = np.pad(x, ((0, 0), (0, 0), (py, pads[2]), (px, pads[3])))
    oh = (xp.shape[2] - k_h) // sy + 1
    ow = (xp.shape[3] - k_w) // sx + 1
    out = np.zeros((x.shape[0], w.shape[0], oh, ow), np.float32)
    for ky in range(k_h):
        for kx in range(k_w):
            patch = xp[:, :, ky:ky + sy * oh:sy, kx:kx + sx * ow:sx]
            out += np.einsum("bihw,oi->bohw", patch, w[:, :, ky, kx])
    return out + b[None, :, None, None]


def run_onnx(model, observation):
    """Evaluates gammarl's ONNX policy graph with numpy, node by node."""
    values = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
    values[model.graph.input[0].name] = observation
    types = {onnx.TensorProto.FLOAT: np.float32, onnx.TensorProto.DOUBLE: np.float64}
    for node in model.graph.node:
        a = {attr.name: onnx.helper.get_attribute_value(attr) for attr in node.attribute}
        x = [values[name] for name in node.input]
        op = node.op_type
        if op == "Cast":
            y = x[0].astype(types[a["to"]])
        elif op in ("Sub", "Div", "Add", "Mul", "Max", "Min"):
            f = {"Sub": np.subtract, "Div": np.divide, "Add": np.add, "Mul": np.multiply,
                 "Max": np.maximum, "Min": np.minimum}[op]
            y = f(x[0], x[1].astype(x[0].dtype))
        elif op == "Clip":
            y = np.clip(x[0], x[1], x[2])
        elif op == "Relu":
            y = np.maximum(x[0], 0)
        elif op == "Tanh":
            y = np.tanh(x[0])
        elif op == "Flatten":
            y = x[0].reshape(x[0].shape[0], -1)
        elif op == "Gemm":
            assert a.get("transB") == 1 and a.get("transA", 0) == 0
            y = x[0] @ x[1].T + x[2]
        elif op == "Conv":
            y = _conv(x[0], x[1], x[2], a["strides"], a["pads"])
        elif op == "ArgMax":
            assert a["axis"] == 1 and a["keepdims"] == 0
            y = np.argmax(x[0], axis=1)
        else:
            raise AssertionError(f"gammarl wrote an operator this evaluator does not know: {op}")
        values[node.output[0]] = y
    return values[model.graph.output[0].name]


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    model = onnx.load(argv[1])
    onnx.checker.check_model(model)
    meta = {p.key: p.value for p in model.metadata_props}
    for key in ("gammarl.env", "gammarl.observation_space", "gammarl.action_space", "gammarl.policy"):
        print(f"{key}: {meta.get(key)}")
    shape = [int(d) for d in meta["gammarl.input_shape"].split(",")]
    values = [float(x) for x in argv[2:]] or [0.0] * int(np.prod(shape))
    obs = np.asarray(values, np.float32).reshape(1, *shape)
    print("action:", run_onnx(model, obs)[0])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
