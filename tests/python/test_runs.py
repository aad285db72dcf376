"""train / load_policy / read_run on a tiny run."""
import os

import numpy as np
import pytest

import gammarl


def test_train_read_and_act(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    summary = gammarl.train(config=config, overrides={"run.total_steps": 1024}, out=str(out))
    assert summary["finished"] and summary["env_steps"] == 1024 and summary["updates"] == 8
    run = gammarl.read_run(str(out))
    episodes, updates = run["episodes"], run["updates"]
    assert len(updates["update"]) == 8 and updates["update"].dtype == np.int64
    assert len(episodes["return"]) == summary["episodes"]
    assert np.all(np.isfinite(updates["policy_loss"]))
    assert run["summary"] is not None and "env_steps = 1024" in run["summary"]
    policy = gammarl.load_policy(str(out))
    env = gammarl.make("CartPole-v1")
    obs, _ = env.reset(seed=0)
    action = policy.act(obs, greedy=True)
    assert isinstance(action, int) and env.action_space.contains(action)
    with pytest.raises(ValueError, match="observation of 3 values"):
        policy.act(np.zeros(3, np.float32))


def test_train_resume_extends_nothing_twice(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    with pytest.raises(ValueError, match="already holds a run"):
        gammarl.train(config=config, out=str(out))
    assert gammarl.train(resume=str(out))["finished"]  # finished already: nothing to do
    with pytest.raises(ValueError, match="not a run folder"):
        gammarl.read_run(str(tmp_path))
    with pytest.raises(ValueError, match="not a run folder"):
        gammarl.load_policy(str(tmp_path))


def test_the_schedule_replays_a_cpp_runs_gamma_sequence(tmp_path, source_dir):
    """The C++ trainer's adaptive schedule and the Python one, on the same inputs: a run with
    the shared critic (whose schedule sees exactly the logged adv_lo, adv_hi and td_error_sq)
    replayed through gammarl.discount gives its gamma and gamma_hi columns."""
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "shared"
    fields = {"critic": "shared", "warmup": 0, "step": 0.05}
    gammarl.train(config=config, out=str(out),
                  overrides={"run.total_steps": 2048, **{f"discount.{k}": v for k, v in fields.items()}})
    updates = gammarl.read_run(str(out))["updates"]
    schedule = gammarl.discount.make("adaptive", **fields)
    moved = 0
    for k in range(len(updates["update"])):
        schedule.observe(advantage_lo=updates["adv_lo"][k], advantage_hi=updates["adv_hi"][k],
                         td_error_sq=updates["td_error_sq"][k], env_steps=updates["env_steps"][k])
        assert schedule.gamma == updates["gamma"][k], k
        assert schedule.log_values()["gamma_hi"] == updates["gamma_hi"][k], k
        moved += abs(schedule.log_values()["moved"])
    assert moved > 0


def test_ctrl_c_checkpoints_and_raises_keyboard_interrupt(tmp_path, source_dir):
    import signal
    import subprocess
    import sys
    import time
    config = os.path.join(source_dir, "configs", "ppo", "cartpole.toml")
    out = tmp_path / "long"
    code = ("import gammarl\n"
            f"gammarl.train(config={config!r}, overrides={{'run.total_steps': 10_000_000}}, out={str(out)!r})\n")
    p = subprocess.Popen([sys.executable, "-c", code], stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not (out / "updates.csv").exists() and time.time() < deadline:
        time.sleep(0.2)
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode != 0 and "KeyboardInterrupt" in err and "resume=" in err
    assert (out / "checkpoints" / "latest").exists()
    assert not (out / "summary.toml").exists()


def test_read_run_leaves_out_a_half_written_line(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    with open(out / "updates.csv", "a") as f:
        f.write("5,640,3")  # a run still writing its next row
    updates = gammarl.read_run(str(out))["updates"]
    assert len(updates["update"]) == 4
    assert updates["env_steps"].dtype == np.int64 and updates["gamma"].dtype == np.float64


def test_policy_act_takes_batches(tmp_path, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    policy = gammarl.load_policy(str(out))
    obs = np.random.default_rng(1).normal(size=(6, 4)).astype(np.float32)
    batch = policy.act(obs)
    assert batch.shape == (6,) and batch.dtype == np.int64
    assert list(batch) == [policy.act(o) for o in obs]
    assert policy.observation_size == 4


def test_policy_act_returns_the_value_and_log_prob(tmp_path, source_dir):
    """return_info=True: (action, value, log_prob), per observation or per batch; the greedy
    action is the most likely one, so its log-probability is at least a sampled one's. (The
    values and log-probabilities are checked against the network by TrainedPolicy.* in C++.)"""
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    policy = gammarl.load_policy(str(out), seed=3)
    obs = np.random.default_rng(2).normal(size=(32, 4)).astype(np.float32)
    actions, values, log_probs = policy.act(obs, return_info=True)
    assert actions.shape == (32,) and values.shape == (32,) and log_probs.shape == (32,)
    assert values.dtype == np.float32 and np.all(log_probs <= 0) and np.all(log_probs >= np.log(0.5) - 1e-6)
    assert list(actions) == list(policy.act(obs))
    one = policy.act(obs[0], return_info=True)
    assert isinstance(one[0], int) and isinstance(one[1], float) and isinstance(one[2], float)
    assert abs(one[1] - values[0]) < 1e-5
    _, _, sampled = policy.act(obs, greedy=False, return_info=True)
    assert np.all(sampled <= log_probs + 1e-6)
    assert 0.0 < policy.gamma < 1.0
    with pytest.raises(ValueError, match="observation"):
        policy.act(np.zeros(5, np.float32))
