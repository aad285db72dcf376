"""gammarl export --format header (issue 38): the header, compiled in a plain C++ program
with no gammarl, gives gammarl's own deterministic actions (Policy.act, greedy) on 1000
observations: the same indices for discrete policies, within 1e-5 for continuous ones, with
the observation normalisation inside."""
import os
import shutil
import subprocess

import numpy as np
import pytest

import gammarl

DRIVER = r"""
#include <cstdio>
#include "policy.hpp"
int main() {
  float obs[gammarl_policy::kObservationSize];
  for (;;) {
    for (int j = 0; j < gammarl_policy::kObservationSize; ++j)
      if (std::scanf("%f", &obs[j]) != 1) return 0;
#ifdef DISCRETE
    std::printf("%d\n", gammarl_policy::act(obs));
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


def _compiled_actions(binary, run, tmp_path, obs, discrete):
    header = tmp_path / "policy.hpp"
    subprocess.run([binary, "export", "--run", str(run), "--format", "header", "--out", str(header)],
                   check=True, capture_output=True)
    (tmp_path / "driver.cpp").write_text(DRIVER)
    exe = tmp_path / "driver"
    flags = ["-DDISCRETE"] if discrete else []
    subprocess.run([os.environ.get("CXX", "c++"), "-std=c++17", "-O2", "-Wall", "-Werror", *flags,
                    "-I", str(tmp_path), str(tmp_path / "driver.cpp"), "-o", str(exe)], check=True)
    text = "\n".join(" ".join(f"{x:.9g}" for x in row) for row in obs)
    out = subprocess.run([str(exe)], input=text, capture_output=True, text=True, check=True).stdout
    return [line.split() for line in out.strip().splitlines()]


@pytest.fixture(scope="module")
def cxx():
    if shutil.which(os.environ.get("CXX", "c++")) is None:
        pytest.skip("no C++ compiler")


@pytest.mark.parametrize("name, env, sets, discrete", [
    ("cartpole", "CartPole-v1", ["run.total_steps=2048"], True),
    ("cartpole-relu-shared", "CartPole-v1",
     ["run.total_steps=2048", "network.activation=\"relu\"", "network.shared=true", "network.hidden=[32,16]"], True),
    ("pendulum-normalised", "Pendulum-v1",
     ["run.total_steps=4096", "run.env=Pendulum-v1", "network.shared=false", "ppo.normalize_observations=true",
      "ppo.normalize_rewards=true"], False),
])
def test_the_header_gives_gammarls_actions(tmp_path, gammarl_binary, source_dir, cxx, name, env, sets, discrete):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    run = tmp_path / name
    _train(gammarl_binary, config, run, *sets)
    rng = np.random.default_rng(0)
    obs = (rng.normal(size=(1000, 4 if discrete else 3)) * 1.5).astype(np.float32)
    policy = gammarl.load_policy(str(run))
    ours = [policy.act(o, greedy=True) for o in obs]
    theirs = _compiled_actions(gammarl_binary, run, tmp_path, obs, discrete)
    assert len(theirs) == len(obs)
    if discrete:
        assert [int(t[0]) for t in theirs] == [int(a) for a in ours]
        assert len(set(int(a) for a in ours)) > 1  # both actions occur: not a constant policy
    else:
        worst = max(abs(float(t[0]) - float(a[0])) for t, a in zip(theirs, ours))
        print(f"{name}: largest difference {worst:.2e} over {len(obs)} observations")
        assert worst <= 1e-5, worst
        assert np.std([float(a[0]) for a in ours]) > 1e-3


def test_what_export_does_not_cover_is_refused(tmp_path, gammarl_binary, source_dir):
    run = tmp_path / "sac"
    _train(gammarl_binary, os.path.join(source_dir, "configs", "sac", "pendulum.toml"), run,
           "run.total_steps=300", "sac.learning_starts=100", "sac.adapt_every=100")
    r = subprocess.run([gammarl_binary, "export", "--run", str(run)], capture_output=True, text=True)
    assert r.returncode == 2 and "export covers PPO policies so far" in r.stderr
