"""The Gymnasium API contract on every registered environment, errors as Python exceptions,
and trajectories equal to the C++ environment's (a recording made by the CLI)."""
import subprocess

import numpy as np
import pytest

import gammarl
from gammarl.spaces import Box, Discrete

NAMES = gammarl.env_names()


def test_every_builtin_is_listed():
    assert {"tetris", "CartPole-v1", "Pendulum-v1", "reach-episodic", "reach-continuing"} <= set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_reset_and_step_types_shapes_and_dtypes(name):
    env = gammarl.make(name)
    obs, info = env.reset(seed=0)
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32
    assert obs.shape == env.observation_space.shape
    assert isinstance(info, dict)
    assert env.observation_space.contains(obs)
    for _ in range(20):
        action = env.action_space.sample()
        assert env.action_space.contains(action)
        obs, reward, terminated, truncated, info = env.step(action)
        assert obs.shape == env.observation_space.shape and obs.dtype == np.float32
        assert isinstance(reward, float) and isinstance(terminated, bool)
        assert isinstance(truncated, bool) and isinstance(info, dict)
        if terminated or truncated:
            # (as a gymnasium.Env, where gymnasium is installed: info["gammarl_episode"])
            episode = info.get("episode", info.get("gammarl_episode"))
            assert episode is not None and episode["l"] >= 1
            obs, info = env.reset()


@pytest.mark.parametrize("name", NAMES)
def test_same_seed_same_trajectory(name):
    def rollout(seed):
        env = gammarl.make(name)
        obs, _ = env.reset(seed=seed)
        out = [obs]
        for _ in range(30):
            obs, reward, terminated, truncated, _ = env.step(env.action_space.sample())
            out += [obs, np.float32(reward)]
            if terminated or truncated:
                out.append(env.reset()[0])
        return out

    a, b, c = rollout(3), rollout(3), rollout(4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_cartpole_terminates_and_pendulum_truncates():
    env = gammarl.Env("CartPole-v1")
    env.reset(seed=1)
    terminated = False
    for _ in range(500):
        _, _, terminated, truncated, info = env.step(0)  # always left: falls over
        if terminated or truncated:
            break
    assert terminated and not truncated and info["episode"]["l"] < 100
    env = gammarl.Env("Pendulum-v1")
    env.reset(seed=1)
    for t in range(200):
        _, _, terminated, truncated, info = env.step(np.zeros(1, np.float32))
    assert truncated and not terminated and info["episode"]["l"] == 200


def test_spaces_are_gymnasium_like():
    env = gammarl.Env("tetris", width=12)  # gammarl's own spaces (gymnasium's: test_gymnasium)
    assert isinstance(env.action_space, Discrete) and env.action_space.n == 48  # 4 x width
    assert isinstance(env.observation_space, Box)
    assert env.observation_space.shape == (2, 20, 12)
    assert env.observation_space.dtype == np.float32
    assert not env.action_space.contains(48) and not env.action_space.contains(-1)
    box = gammarl.make("Pendulum-v1").action_space
    assert box.shape == (1,) and box.low[0] == -2.0 and box.high[0] == 2.0
    assert not box.contains(np.array([3.0], np.float32))


def test_errors_carry_gammarl_messages():
    with pytest.raises(ValueError, match="tetris"):  # the known names are listed
        gammarl.make("no-such-env")
    with pytest.raises(ValueError, match=r"width.*\[4, 16\]"):
        gammarl.make("tetris", width=2)
    with pytest.raises(ValueError, match="unknown"):
        gammarl.make("tetris", colour=1)
    env = gammarl.make("tetris")
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match="Discrete"):
        env.step(36)
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=-1)


def test_tetris_renders_as_text():
    env = gammarl.make("tetris")
    env.reset(seed=0)
    env.step(0)
    text = env.render()
    assert isinstance(text, str) and text.count("\n") >= 20
    with pytest.raises(ValueError, match="no text rendering"):
        gammarl.make("CartPole-v1").render()


@pytest.mark.parametrize("agent,seed", [("random", 5), ("heuristic", 7)])
def test_tetris_replays_a_game_recorded_by_the_cli(gammarl_binary, tmp_path, agent, seed):
    record = tmp_path / "game.toml"
    subprocess.run([gammarl_binary, "play", "tetris", "--agent", agent, "--episodes", "1",
                    "--seed", str(seed), "--set", "max_pieces=300", "--record", str(record)],
                   check=True, capture_output=True)
    import tomllib
    game = tomllib.loads(record.read_text())
    env = gammarl.make("tetris", max_pieces=300)
    env.reset(seed=game["seed"])
    for k, action in enumerate(game["actions"]):
        _, _, terminated, truncated, info = env.step(action)
        assert (terminated or truncated) == (k == len(game["actions"]) - 1)
    assert info["episode"]["lines_cleared"] == game["lines_cleared"]
    assert info["episode"]["pieces_placed"] == game["pieces_placed"]
    if agent == "heuristic":
        assert game["lines_cleared"] > 0


def test_goal_envs_follow_the_goal_env_convention():
    env = gammarl.make("reach-episodic")
    obs, info = env.reset(seed=2)
    assert info["achieved_goal"].shape == (3,) and info["desired_goal"].shape == (3,)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert {"achieved_goal", "desired_goal", "is_success", "failure"} <= set(info)
    # compute_reward gives the environment's own reward for the step it took.
    assert env.compute_reward(info["achieved_goal"], info["desired_goal"], info) == reward
    # Reaching the desired goal is a success reward; batched over two goals.
    goal = info["desired_goal"]
    both = env.compute_reward(np.stack([goal, goal + 1.0]), np.stack([goal, goal]),
                              [{"achieved_before": goal}, {"achieved_before": goal + 1.0}])
    assert both.shape == (2,) and both[0] > 0 and both[1] == 0
    with pytest.raises(ValueError, match="not goal-conditioned"):
        gammarl.make("tetris").compute_reward(goal, goal, {})


def test_actions_and_seeds_must_be_integers():
    env = gammarl.make("tetris")
    env.reset(seed=np.int64(3))
    for bad in (1.7, True, np.array([0.5])):
        with pytest.raises(ValueError, match="integer"):
            env.step(bad)
    env.step(np.int64(3))
    env.step(np.array([4]))
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=1.5)
    with pytest.raises(ValueError, match="render_mode"):
        gammarl.make("CartPole-v1", render_mode="ansi")


def test_goal_rewards_batched_drawn_and_checked():
    env = gammarl.make("reach-episodic", goal_rewards=[1, 2, 3, 4, 5, 6, 7, 8])
    _, info = env.reset(seed=4)
    goal = info["desired_goal"]
    rewards = env.compute_reward(np.stack([goal] * 16), goal, [{"achieved_before": goal}] * 16)
    assert rewards.shape == (16,) and set(rewards) <= set(range(1, 9)) and len(set(rewards)) > 1
    assert env.compute_terminated(goal, goal, {}) is True  # success ends the episodic task
    far = goal + 1.0
    assert env.compute_terminated(far, goal, {}) is False
    assert env.compute_terminated(far, goal, {"failure": True}) is True
    with pytest.raises(ValueError, match="2 infos for 3 goals"):
        env.compute_reward(np.stack([goal] * 3), goal, [{}, {}])
    with pytest.raises(ValueError, match="one info per row"):
        env.compute_reward(np.stack([goal] * 3), goal, {"achieved_before": goal})
    with pytest.raises(ValueError, match="3 values"):
        env.compute_reward(goal[:2], goal[:2], {})


def test_rgb_array_renders_tetris_and_the_reach_tasks():
    for name in ("tetris", "reach-episodic", "reach-continuing"):
        env = gammarl.make(name, render_mode="rgb_array")
        env.reset(seed=4)
        first = env.render()
        assert first.dtype == np.uint8 and first.ndim == 3 and first.shape[2] == 3
        for _ in range(3):
            env.step(env.action_space.sample())
        assert env.render().shape == first.shape and not np.array_equal(env.render(), first)
    with pytest.raises(ValueError, match="'rgb_array' is invalid for chain"):
        gammarl.make("chain", render_mode="rgb_array")
