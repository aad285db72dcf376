"""gammarl export (issue 38): both formats give gammarl's own deterministic actions
(Policy.act, greedy) on 1000 observations, for every policy kind export covers: PPO's mlp
(tanh, relu and shared; discrete, and continuous with the observation normalisation inside),
PPO's cnn (Tetris) and SAC's actor. Discrete policies must give the same indices, continuous
ones agree within 1e-5.

- The header is compiled with -Wall -Werror into a plain C++ program that includes nothing of
  gammarl's.
- The ONNX model passes python3-onnx's checker and is run by a small numpy evaluator of the
  operators gammarl writes (examples/python/onnx_policy.py's `run_onnx`; Debian's onnx 1.12
  has no reference evaluator); its metadata names the spaces."""
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import gammarl

onnx = pytest.importorskip("onnx")
from onnx import numpy_helper  # noqa: E402


@pytest.fixture(scope="module")
def run_onnx(example):
    """examples/python/onnx_policy.py's numpy evaluator of the graph."""
    return example("python", "onnx_policy").run_onnx

DRIVER = r"""
#include <cstdio>
#include "policy.hpp"
int main() {
  static float obs[gammarl_policy::kObservationSize];
  for (;;) {
    for (int j = 0; j < gammarl_policy::kObservationSize; ++j)
      if (std::scanf("%f", &obs[j]) != 1) return 0;
    float out[gammarl_policy::kActionSize];
    gammarl_policy::forward(obs, out);  // the outputs act() applies its rule to
#ifdef DISCRETE
    const int a = gammarl_policy::act(obs);
    for (int k = 0; k < gammarl_policy::kActionSize; ++k)
      if (out[k] > out[a]) return 3;  // act() is not the argmax of forward()
    std::printf("%d\n", a);
#else
    float a[gammarl_policy::kActionSize];
    gammarl_policy::act(obs, a);
    for (int j = 0; j < gammarl_policy::kActionSize; ++j) std::printf("%.9g ", a[j]);
    std::printf("\n");
#endif
  }
}
"""


def _train(binary, config, out, *sets):
    args = [binary, "train", "--config", config, "--out", str(out), "--quiet"]
    for s in sets:
        args += ["--set", s]
    subprocess.run(args, check=True, capture_output=True)


def _export(binary, run, fmt, out):
    r = subprocess.run([binary, "export", "--run", str(run), "--format", fmt, "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r.stdout


def _header_actions(binary, run, tmp_path, obs, discrete):
    header = tmp_path / "policy.hpp"
    _export(binary, run, "header", header)
    (tmp_path / "driver.cpp").write_text(DRIVER)
    exe = tmp_path / "driver"
    flags = ["-DDISCRETE"] if discrete else []
    subprocess.run([os.environ.get("CXX", "c++"), "-std=c++17", "-O2", "-Wall", "-Werror", *flags,
                    "-I", str(tmp_path), str(tmp_path / "driver.cpp"), "-o", str(exe)], check=True)
    text = "\n".join(" ".join(f"{x:.9g}" for x in row.ravel()) for row in obs)
    out = subprocess.run([str(exe)], input=text, capture_output=True, text=True, check=True).stdout
    rows = [line.split() for line in out.strip().splitlines()]
    return np.asarray(rows, np.int64 if discrete else np.float64).reshape(len(rows), -1)


def _onnx_actions(binary, run, tmp_path, obs, run_onnx):
    path = tmp_path / "policy.onnx"
    _export(binary, run, "onnx", path)
    model = onnx.load(str(path))
    onnx.checker.check_model(model)
    meta = {p.key: p.value for p in model.metadata_props}
    shape = [int(d) for d in meta["gammarl.input_shape"].split(",")]
    return run_onnx(model, obs.reshape(len(obs), *shape).astype(np.float32)), meta


def _fixture(source_dir, *parts):
    return os.path.join(source_dir, *parts)


CASES = {
    "ppo-cartpole": (("tests", "fixtures", "tiny_ppo_cartpole.toml"), ["run.total_steps=2048"]),
    "ppo-cartpole-relu-shared": (("tests", "fixtures", "tiny_ppo_cartpole.toml"),
                                 ["run.total_steps=2048", "network.activation=\"relu\"",
                                  "network.shared=true", "network.hidden=[32,16]"]),
    "ppo-pendulum-normalised": (("tests", "fixtures", "tiny_ppo_cartpole.toml"),
                                ["run.total_steps=4096", "run.env=Pendulum-v1",
                                 "ppo.normalize_observations=true", "ppo.normalize_rewards=true"]),
    "ppo-tetris-cnn": (("configs", "ppo", "tetris.toml"),
                       ["run.total_steps=1024", "run.env_threads=1"]),
    "sac-pendulum": (("configs", "sac", "pendulum.toml"),
                     ["run.total_steps=600", "sac.learning_starts=100", "sac.adapt_every=300"]),
    "sac-pendulum-tanh": (("configs", "sac", "pendulum.toml"),
                          ["run.total_steps=600", "sac.learning_starts=100", "sac.adapt_every=300",
                           "sac.relu=false", "sac.hidden=[32]"]),
}


@pytest.fixture(scope="module")
def cxx():
    if shutil.which(os.environ.get("CXX", "c++")) is None:
        pytest.skip("no C++ compiler")


def _observations(name, size, rng):
    if "tetris" in name:  # two binary images (board, falling piece), at random
        return (rng.random((1000, size)) < 0.3).astype(np.float32)
    return (rng.normal(size=(1000, size)) * 1.5).astype(np.float32)


@pytest.mark.parametrize("name", list(CASES))
def test_both_formats_give_gammarls_actions(tmp_path, gammarl_binary, source_dir, cxx, run_onnx, name):
    config, sets = CASES[name]
    run = tmp_path / name
    _train(gammarl_binary, _fixture(source_dir, *config), run, *sets)
    policy = gammarl.load_policy(str(run))
    obs = _observations(name, policy.observation_size, np.random.default_rng(0))
    ours = np.asarray(policy.act(obs, greedy=True))
    discrete = ours.ndim == 1 and ours.dtype.kind == "i"
    header = _header_actions(gammarl_binary, run, tmp_path, obs, discrete)
    from_onnx, meta = _onnx_actions(gammarl_binary, run, tmp_path, obs, run_onnx)
    assert meta["gammarl.algo"] == name.split("-")[0]
    assert meta["gammarl.observation_space"].startswith("Box(")
    if discrete:
        assert meta["gammarl.action_space"].startswith("Discrete(")
        assert from_onnx.dtype == np.int64
        assert len(np.unique(ours)) > 1  # several actions occur: not a constant policy
        print(f"{name}: header {np.sum(header[:, 0] != ours)} and ONNX {np.sum(from_onnx != ours)} "
              f"of {len(obs)} actions differ")
        np.testing.assert_array_equal(header[:, 0], ours)
        np.testing.assert_array_equal(from_onnx, ours)
    else:
        assert meta["gammarl.action_space"].startswith("Box(")
        ours = ours.reshape(len(obs), -1)
        worst_header = np.max(np.abs(header - ours))
        worst_onnx = np.max(np.abs(from_onnx - ours))
        print(f"{name}: largest difference header {worst_header:.2e}, ONNX {worst_onnx:.2e} "
              f"over {len(obs)} observations")
        assert worst_header <= 1e-5 and worst_onnx <= 1e-5, (worst_header, worst_onnx)
        assert np.std(ours[:, 0]) > 1e-3  # not a constant policy


def test_the_evaluator_can_fail(tmp_path, gammarl_binary, source_dir, run_onnx):
    """The numpy evaluator sees a changed weight (the comparison above is not vacuous)."""
    config, sets = CASES["ppo-pendulum-normalised"]
    run = tmp_path / "run"
    _train(gammarl_binary, _fixture(source_dir, *config), run, *sets)
    path = tmp_path / "policy.onnx"
    _export(gammarl_binary, run, "onnx", path)
    model = onnx.load(str(path))
    obs = np.random.default_rng(1).normal(size=(50, 3)).astype(np.float32)
    before = run_onnx(model, obs)
    gemm = next(n for n in model.graph.node if n.op_type == "Gemm")
    weight = next(t for t in model.graph.initializer if t.name == gemm.input[1])
    changed = numpy_helper.to_array(weight).copy()
    changed[0, 0] += 0.5
    weight.CopyFrom(numpy_helper.from_array(changed, weight.name))
    assert np.max(np.abs(run_onnx(model, obs) - before)) > 1e-4


def test_the_onnx_example_runs_an_exported_policy(tmp_path, gammarl_binary, source_dir):
    config, sets = CASES["ppo-pendulum-normalised"]
    run = tmp_path / "run"
    _train(gammarl_binary, _fixture(source_dir, *config), run, *sets)
    _export(gammarl_binary, run, "onnx", run / "policy.onnx")
    script = os.path.join(source_dir, "examples", "python", "onnx_policy.py")
    out = subprocess.run([sys.executable, script, str(run / "policy.onnx"), "1.0", "0.0", "0.5"],
                         capture_output=True, text=True, check=True).stdout
    assert "gammarl.env: Pendulum-v1" in out and "gammarl.action_space: Box(" in out
    action = float(out.split("action:")[1].strip().strip("[]"))
    ours = gammarl.load_policy(str(run)).act(np.asarray([1.0, 0.0, 0.5], np.float32))
    assert abs(action - float(ours[0])) < 1e-5


def test_a_run_without_a_checkpoint_is_refused(tmp_path, gammarl_binary):
    (tmp_path / "empty").mkdir()
    r = subprocess.run([gammarl_binary, "export", "--run", str(tmp_path / "empty"), "--format", "onnx"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "empty" in r.stderr
