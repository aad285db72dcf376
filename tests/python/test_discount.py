"""The schedules with hand-computed expectations (shared/design/discount.md), and GAE."""
import math

import numpy as np
import pytest

import gammarl
from gammarl import discount


def test_fixed_is_constant():
    s = discount.make("fixed", gamma=0.9)
    for k in range(5):
        s.observe(advantage_lo=k, advantage_hi=-k, td_error_sq=1.0, env_steps=100 * k)
        assert s.gamma == 0.9 and s.frozen  # never changes: frozen from the start


def test_progressive_follows_its_closed_form():
    s = discount.make("progressive", gamma0=0.9, rate=0.5, gamma_max=0.99, epoch_steps=1000)
    for steps in (1000, 2000, 3000, 10000):
        s.observe(env_steps=steps)
        k = steps // 1000
        assert s.gamma == pytest.approx(min(0.99, 1 - 0.1 * 0.5**k))


def test_adaptive_rule_by_hand():
    s = discount.make("adaptive", gamma_lo=0.5, gamma_hi=0.99, step=0.1, warmup=0)
    assert s.gamma == 0.5 and s.probe_gammas == [0.5, 0.99]
    s.observe(advantage_lo=1.0, advantage_hi=2.0, td_error_sq=1.0)  # sigma_1 = 1: lo += c
    assert s.gamma == pytest.approx(0.6) and s.log_values()["moved"] == 1
    s.observe(advantage_lo=3.0, advantage_hi=1.0, td_error_sq=2.0)  # sigma = 1 + |1-2|/2
    assert s.log_values()["sigma"] == pytest.approx(1.5)
    assert s.log_values()["gamma_hi"] == pytest.approx(0.99 - 0.1 / 1.5)
    assert s.gamma == pytest.approx(0.6)
    saved = s.state()
    for _ in range(10):  # raise gamma_lo until it meets gamma_hi: frozen
        s.observe(advantage_lo=0.0, advantage_hi=1.0, td_error_sq=2.0)
    assert s.frozen and s.probe_gammas == []
    assert s.gamma == pytest.approx(0.99 - 0.1 / 1.5)
    again = discount.make("adaptive", gamma_lo=0.5, gamma_hi=0.99, step=0.1, warmup=0)
    again.load_state(saved)
    assert again.gamma == pytest.approx(0.6) and not again.frozen


def test_min_z_gate_uses_the_per_sample_advantages():
    s = discount.make("adaptive", step=0.1, warmup=0, min_z=2.0)
    rng = np.random.default_rng(0)
    noisy_lo, noisy_hi = rng.normal(0, 10, 100), rng.normal(0.1, 10, 100)
    s.observe(advantage_lo=noisy_lo.mean(), advantage_hi=noisy_hi.mean(), td_error_sq=1.0,
              samples_lo=noisy_lo, samples_hi=noisy_hi)
    assert s.gamma == 0.5 and s.log_values()["moved"] == 0  # within two standard errors
    lo, hi = np.zeros(100), np.ones(100)
    s.observe(advantage_lo=0.0, advantage_hi=1.0, td_error_sq=1.0, samples_lo=lo, samples_hi=hi)
    assert s.gamma > 0.5


def test_bad_fields_are_named():
    with pytest.raises(ValueError, match="no_such"):
        discount.make("adaptive", no_such=1)
    with pytest.raises(ValueError, match="kind"):
        discount.make("sometimes")


def test_gae_by_hand_for_two_discounts():
    # One environment, three steps, the episode terminates at the last one.
    rewards = np.array([[1.0], [0.0], [2.0]])
    values = np.array([[0.5], [0.2], [0.1]])
    next_values = np.array([[0.2], [0.1], [0.0]])
    term = np.array([[0], [0], [1]])
    adv, ret, td = discount.gae(rewards, values, next_values, term, term, [0.5, 0.9], lam=1.0)
    assert adv.shape == (2, 3, 1) and len(td) == 2
    for h, g in enumerate([0.5, 0.9]):
        d = [1 + g * 0.2 - 0.5, 0 + g * 0.1 - 0.2, 2 - 0.1]
        a2 = d[2]
        a1 = d[1] + g * a2
        a0 = d[0] + g * a1
        assert adv[h, :, 0] == pytest.approx([a0, a1, a2], abs=1e-6)
        assert ret[h, :, 0] == pytest.approx([a0 + 0.5, a1 + 0.2, a2 + 0.1], abs=1e-6)
        assert td[h] == pytest.approx(sum(x * x for x in d) / 3, abs=1e-6)


def test_bad_values_and_states_are_named():
    with pytest.raises(ValueError, match="discount.gamma_lo = '0.5' is invalid: expected a number"):
        discount.make("adaptive", gamma_lo="0.5")
    with pytest.raises(ValueError, match="gamma_lo < gamma_hi"):
        discount.make("adaptive", gamma_lo=0.9, gamma_hi=0.9)
    with pytest.raises(ValueError, match="the state has no '.*' .*take it from state"):
        discount.make("adaptive").load_state({"gamma_lo": 0.6})


def test_gae_bootstraps_a_truncated_step_and_checks_shapes():
    # Two steps of one env; the first ends by truncation: no advantage flows across it, and
    # its next value (V of the final observation, 0.7) is bootstrapped.
    rewards, values = np.array([[1.0], [2.0]]), np.array([[0.5], [0.4]])
    next_values, term, ended = np.array([[0.7], [0.3]]), np.array([[0], [0]]), np.array([[1], [0]])
    adv, ret, td = discount.gae(rewards, values, next_values, term, ended, 0.9, lam=0.95)
    assert adv[:, 0] == pytest.approx([1 + 0.9 * 0.7 - 0.5, 2 + 0.9 * 0.3 - 0.4], abs=1e-6)
    with pytest.raises(ValueError, match=r"must be \(2, 1\)"):
        discount.gae(rewards, values.T, next_values.T, term.T, ended.T, 0.9)
