"""The discount schedules in other people's training loops: gammarl.sb3's hook (SB3's
callback without SB3) and the CleanRL-style script's discount step (without torch), held to
the C++ schedule's outputs: the gamma column of C++ runs fed the same inputs."""
import os
from types import SimpleNamespace

import numpy as np
import pytest

import gammarl
from gammarl.sb3 import DiscountHook, LinearProbes, Measurement, Rollout, rollout_of


def _tiny(source_dir):
    return os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")


def _rollout(env_steps, t=4, n=2, obs=3, seed=0):
    rng = np.random.default_rng(seed)
    return Rollout(rng.normal(size=(t, n, obs)), rng.normal(size=(t, n)),
                   rng.random((t, n)) < 0.2, rng.normal(size=(n, obs)), env_steps)


def test_the_hook_follows_a_cpp_progressive_run(tmp_path, source_dir):
    fields = {"gamma0": 0.6, "rate": 0.8, "gamma_max": 0.97, "epoch_steps": 256}
    out = tmp_path / "progressive"
    gammarl.train(config=_tiny(source_dir), out=str(out), overrides={
        "run.total_steps": 4096, "discount.kind": "progressive",
        **{f"discount.{k}": v for k, v in fields.items()}})
    updates = gammarl.read_run(str(out))["updates"]
    hook = DiscountHook(gammarl.discount.make("progressive", **fields))
    gammas = [hook.after_rollout(_rollout(int(s))) for s in updates["env_steps"]]
    assert gammas == list(updates["gamma"]) and len(set(gammas)) > 5


class _Replay:
    """Probes that report a C++ run's logged measurements, one update at a time."""

    def __init__(self, updates):
        self.updates, self.k = updates, 0

    def measure(self, rollout):
        u, k = self.updates, self.k
        self.k += 1
        return Measurement(u["adv_lo"][k], u["adv_hi"][k], u["td_error_sq"][k])


def test_the_hook_follows_a_cpp_adaptive_run_given_its_measurements(tmp_path, source_dir):
    fields = {"critic": "shared", "warmup": 0, "step": 0.05}
    out = tmp_path / "adaptive"
    gammarl.train(config=_tiny(source_dir), out=str(out), overrides={
        "run.total_steps": 2048, **{f"discount.{k}": v for k, v in fields.items()}})
    updates = gammarl.read_run(str(out))["updates"]
    hook = DiscountHook(gammarl.discount.make("adaptive", **fields), probes=_Replay(updates))
    gammas = [hook.after_rollout(_rollout(int(s))) for s in updates["env_steps"]]
    assert gammas == list(updates["gamma"])
    assert [h["gamma_hi"] for h in hook.history] == list(updates["gamma_hi"])
    assert len(set(gammas)) > 1


def test_linear_probes_by_hand():
    """gamma = 0: A(s_t) = r_t - V(s_t); the first measure (V = 0) gives the rewards, then V is
    the ridge fit of the returns (the rewards) on [s, 1]."""
    r = _rollout(0, t=6, n=3, obs=2, seed=4)
    probes = LinearProbes([0.0, 0.0], lam=0.9, ridge=1e-9)
    m = probes.measure(r)
    assert m.advantage_lo == pytest.approx(float(np.mean(r.rewards.astype(np.float32))), rel=1e-6)
    x = LinearProbes.features(r.observations, 2).reshape(-1, 3)
    expected, *_ = np.linalg.lstsq(x, r.rewards.astype(np.float32).astype(np.float64).ravel(), rcond=None)
    np.testing.assert_allclose(probes.weights[0], expected, rtol=1e-5, atol=1e-7)
    m2 = probes.measure(r)
    residual = r.rewards.ravel() - x @ expected
    assert m2.advantage_lo == pytest.approx(float(np.mean(residual)), abs=1e-5)
    assert m2.td_error_sq == pytest.approx(float(np.mean(residual ** 2)), rel=1e-4)


def test_the_hook_measures_with_its_own_probes_while_the_rule_adapts():
    hook = DiscountHook(gammarl.discount.make("adaptive", warmup=1))
    for k in range(5):
        hook.after_rollout(_rollout(100 * (k + 1), seed=k))
    assert isinstance(hook.probes, LinearProbes)
    assert hook.probes.gammas == [0.5, 0.99] and len(hook.history) == 5


def test_an_sb3_buffer_becomes_a_rollout():
    starts = np.array([[1, 1], [0, 0], [1, 0], [0, 1]], bool)
    buffer = SimpleNamespace(observations=np.zeros((4, 2, 3)), rewards=np.ones((4, 2)),
                             episode_starts=starts)
    r = rollout_of(buffer, np.zeros((2, 3)), 8)
    np.testing.assert_array_equal(r.ended, [[0, 0], [1, 0], [0, 1], [0, 0]])


def test_the_callback_needs_stable_baselines3_only_when_built():
    try:
        import stable_baselines3  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError):
            gammarl.sb3.DiscountCallback(gammarl.discount.make())


# The CleanRL-style script (examples/cleanrl/ppo_discount.py): its numpy discount step.
@pytest.fixture(scope="module")
def cleanrl(example):
    return example("cleanrl", "ppo_discount")


def test_the_scripts_gae_is_cleanrls_loop(cleanrl):
    """gammarl.discount.gae in the script gives CleanRL's own advantage loop's numbers."""
    rng = np.random.default_rng(1)
    T, N, gamma, lam = 7, 3, 0.97, 0.9
    rewards, values = rng.normal(size=(T, N)), rng.normal(size=(T, N))
    dones = (rng.random((T, N)) < 0.3).astype(np.float32)  # CleanRL: done *before* step t
    next_value, next_done = rng.normal(size=N), (rng.random(N) < 0.3).astype(np.float32)
    expected = np.zeros((T, N))
    lastgaelam = 0
    for t in reversed(range(T)):  # cleanrl/ppo.py, verbatim in numpy
        if t == T - 1:
            nextnonterminal, nextvalues = 1.0 - next_done, next_value
        else:
            nextnonterminal, nextvalues = 1.0 - dones[t + 1], values[t + 1]
        delta = rewards[t] + gamma * nextvalues * nextnonterminal - values[t]
        expected[t] = lastgaelam = delta + gamma * lam * nextnonterminal * lastgaelam
    advantages, returns = cleanrl.advantages(rewards, values, dones, next_value, next_done, gamma, lam)
    np.testing.assert_allclose(advantages, expected, rtol=1e-5, atol=1e-5)
    np.testing.assert_allclose(returns, expected + values, rtol=1e-5, atol=1e-5)


def test_the_scripts_discount_step_follows_a_cpp_adaptive_run(tmp_path, source_dir, cleanrl):
    """The script's discount step, given a C++ run's measurements as its probes' advantages,
    moves gamma as the C++ run did."""
    fields = {"critic": "shared", "warmup": 0, "step": 0.05}
    out = tmp_path / "adaptive"
    gammarl.train(config=_tiny(source_dir), out=str(out), overrides={
        "run.total_steps": 2048, **{f"discount.{k}": v for k, v in fields.items()}})
    u = gammarl.read_run(str(out))["updates"]
    schedule = gammarl.discount.make("adaptive", **fields)
    for k in range(len(u["update"])):
        lo, hi = np.full((2, 2), u["adv_lo"][k]), np.full((2, 2), u["adv_hi"][k])
        gamma = cleanrl.discount_step(schedule, lo, hi, u["td_error_sq"][k], int(u["env_steps"][k]))
        assert gamma == u["gamma"][k], k
