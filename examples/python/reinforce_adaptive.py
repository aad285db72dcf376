#!/usr/bin/env python3
"""REINFORCE on a gammarl environment, learning with the paper's adaptive discount, in numpy.

A linear softmax policy on CartPole's 4 numbers (plus a bias) learns from batches of whole
episodes. Two linear critics, one per discount the adaptive rule compares (gamma_lo and
gamma_hi, `schedule.probe_gammas`), are fitted by least squares to each discount's returns;
their advantages (return minus baseline) are what the schedule observes after every update,
and the policy learns with gamma_lo's advantages. Run it:

    PYTHONPATH=build/python python3 examples/python/reinforce_adaptive.py --iterations 150

It prints each update's mean episode return and the discount; gamma starts at 0.5, rises
while the longer-horizon advantages look better, and freezes once the two bounds meet.
"""
import argparse

import numpy as np

import gammarl


def features(obs):
    return np.append(obs, 1.0)


def discounted(rewards, gamma):
    out, g = np.zeros(len(rewards)), 0.0
    for t in reversed(range(len(rewards))):
        g = rewards[t] + gamma * g
        out[t] = g
    return out


def fit_critic(x, y, ridge=1e-3):
    return np.linalg.solve(x.T @ x + ridge * np.eye(x.shape[1]), x.T @ y)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="CartPole-v1")
    parser.add_argument("--iterations", type=int, default=150)
    parser.add_argument("--episodes", type=int, default=8, help="episodes per update")
    parser.add_argument("--lr", type=float, default=2.0)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    env = gammarl.make(args.env)
    if not isinstance(env.action_space, gammarl.spaces.Discrete):
        raise SystemExit(f"{args.env}: this example needs discrete actions")
    n_actions, dim = env.action_space.n, env.observation_space.shape[0] + 1
    rng = np.random.default_rng(args.seed)
    theta = np.zeros((dim, n_actions))
    schedule = gammarl.discount.make("adaptive", gamma_lo=0.5, gamma_hi=0.99, step=0.02, warmup=3)
    env_steps, seed = 0, args.seed

    for it in range(args.iterations):
        xs, actions, rewards_per_episode, returns = [], [], [], []
        for _ in range(args.episodes):
            obs, _ = env.reset(seed=seed)
            seed += 1
            ep_x, ep_r = [], []
            while True:
                x = features(obs)
                logits = x @ theta
                p = np.exp(logits - logits.max())
                p /= p.sum()
                a = int(rng.choice(n_actions, p=p))
                obs, r, terminated, truncated, info = env.step(a)
                ep_x.append(x)
                actions.append(a)
                ep_r.append(r)
                if terminated or truncated:
                    break
            xs.append(np.array(ep_x))
            rewards_per_episode.append(np.array(ep_r))
            returns.append(info["episode"]["r"])
            env_steps += len(ep_r)
        x = np.concatenate(xs)
        gamma = schedule.gamma
        probes = schedule.probe_gammas or [gamma]
        # Each probe discount's returns, a least-squares critic for them, its advantages.
        advantages, td_sq = [], 0.0
        for k, g in enumerate(probes):
            target = np.concatenate([discounted(r, g) for r in rewards_per_episode])
            w = fit_critic(x, target)
            advantages.append(target - x @ w)
            if k == 0:  # TD errors of the gamma_lo critic, for the rule's step scaling
                deltas = []
                for ex, er in zip(xs, rewards_per_episode):
                    v = ex @ w
                    nxt = np.append(v[1:], 0.0)
                    deltas.append(er + g * nxt - v)
                td_sq = float(np.mean(np.concatenate(deltas) ** 2))
        if not schedule.frozen:
            schedule.observe(advantage_lo=advantages[0].mean(), advantage_hi=advantages[-1].mean(),
                             td_error_sq=td_sq, env_steps=env_steps,
                             samples_lo=advantages[0], samples_hi=advantages[-1])
        # The policy gradient with gamma's (the learning discount's) advantages.
        learn = np.concatenate([discounted(r, gamma) for r in rewards_per_episode])
        adv = learn - x @ fit_critic(x, learn)
        adv = (adv - adv.mean()) / (adv.std() + 1e-8)
        logits = x @ theta
        p = np.exp(logits - logits.max(axis=1, keepdims=True))
        p /= p.sum(axis=1, keepdims=True)
        one_hot = np.eye(n_actions)[actions]
        theta += args.lr * x.T @ ((one_hot - p) * adv[:, None]) / len(adv)
        print(f"update {it + 1:4d} | mean return {np.mean(returns):7.2f} | gamma {gamma:.3f}"
              f"{' (frozen)' if schedule.frozen else ''}", flush=True)


if __name__ == "__main__":
    main()
