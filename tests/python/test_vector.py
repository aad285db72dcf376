"""The vector env against N single environments with the same seeds and actions."""
import numpy as np
import pytest

import gammarl


@pytest.mark.parametrize("name,threads", [("tetris", 2), ("CartPole-v1", 1), ("Pendulum-v1", 2),
                                          ("reach-episodic", 2), ("reach-continuing", 1)])
def test_vector_env_equals_single_envs(name, threads):
    n, seed = 4, 10
    vec = gammarl.VectorEnv(name, num_envs=n, threads=threads, seed=seed)
    singles = [gammarl.make(name) for _ in range(n)]
    obs, _ = vec.reset()
    assert obs.shape == (n, *vec.single_observation_space.shape) and obs.dtype == np.float32
    for i, env in enumerate(singles):  # env i is seeded seed + i
        assert np.array_equal(obs[i], env.reset(seed=seed + i)[0])
    rng = np.random.default_rng(0)
    ended_any = False
    for _ in range(300):
        if isinstance(vec.single_action_space, gammarl.spaces.Discrete):
            actions = rng.integers(vec.single_action_space.n, size=n)
        else:
            space = vec.single_action_space
            actions = rng.uniform(space.low, space.high, size=(n, *space.shape)).astype(np.float32)
        obs, rewards, terminated, truncated, info = vec.step(actions)
        for i, env in enumerate(singles):
            o, r, te, tr, step_info = env.step(actions[i])
            assert r == pytest.approx(float(rewards[i]), abs=1e-6) and te == terminated[i] and tr == truncated[i]
            assert bool(info["failure"][i]) == step_info.get("failure", False)
            if te or tr:  # same-step autoreset: obs is the next episode's first observation
                ended_any = True
                assert info["_final_observation"][i]
                assert np.array_equal(info["final_observation"][i], o)
                o, _ = env.reset()
            assert np.array_equal(obs[i], o)
    # (reach-continuing ends only at a collision: random motions may go 300 steps without one)
    assert ended_any or name == "reach-continuing"


def test_arrays_are_fresh_each_step_and_bad_actions_are_refused():
    vec = gammarl.VectorEnv("CartPole-v1", num_envs=2, seed=0)
    first, _ = vec.reset()
    kept = first.copy()
    vec.step(np.array([0, 1]))
    assert np.array_equal(first, kept)  # not overwritten by the next step
    with pytest.raises(ValueError, match="3 actions for 2"):
        vec.step(np.array([0, 1, 0]))
    with pytest.raises(ValueError, match="not in Discrete"):
        vec.step(np.array([0, 5]))
    with pytest.raises(ValueError, match="num_envs"):
        gammarl.VectorEnv("CartPole-v1", num_envs=0)


def test_reset_without_a_seed_starts_new_episodes_reproducibly():
    def two_resets(seed):
        vec = gammarl.VectorEnv("tetris", num_envs=3, seed=seed)
        return vec.reset()[0], vec.reset()[0]

    a1, a2 = two_resets(5)
    b1, b2 = two_resets(5)
    assert np.array_equal(a1, b1) and np.array_equal(a2, b2)
    assert not np.array_equal(a1, a2)
    vec = gammarl.VectorEnv("Pendulum-v1", num_envs=3, seed=0)
    vec.reset()
    sample = vec.action_space.sample()
    assert sample.shape == (3, 1) and vec.action_space.contains(sample)
    vec.step(sample)
    with pytest.raises(ValueError, match="action values"):
        vec.step(np.zeros((2, 1), np.float32))
    tetris = gammarl.VectorEnv("tetris", num_envs=2, seed=0)
    tetris.reset()
    with pytest.raises(ValueError, match="integers"):
        tetris.step(np.array([0.5, 1.5]))


def test_final_info_has_gymnasiums_shape_for_cleanrls_logging_loop():
    """CleanRL's ppo.py logs episodes with `if "final_info" in infos: for info in
    infos["final_info"]: if info and "episode" in info: ...`: it must see every episode that
    info["episodes"] lists, with the same return and length, and nothing on other steps."""
    envs = gammarl.VectorEnv("CartPole-v1", num_envs=4, seed=1)
    envs.reset(seed=1)
    logged, listed, steps_without = [], [], 0
    for _ in range(200):
        _, _, terminated, truncated, infos = envs.step(envs.action_space.sample())
        listed += [(e["env"], e["return"], e["length"]) for e in infos["episodes"]]
        if "final_info" in infos:  # CleanRL's loop, as written there
            assert infos["_final_info"].dtype == bool and infos["final_info"].shape == (4,)
            assert np.array_equal(infos["_final_info"], terminated | truncated)
            for i, info in enumerate(infos["final_info"]):
                if info and "episode" in info:
                    logged.append((i, float(info["episode"]["r"]), int(info["episode"]["l"])))
                else:
                    assert not infos["_final_info"][i]
        else:
            steps_without += 1
            assert not np.any(terminated | truncated)
    assert len(logged) > 10 and logged == listed and steps_without > 0
