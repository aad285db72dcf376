#!/usr/bin/env python3
"""CleanRL's single-file PPO (cleanrl/ppo.py: CartPole, 4 envs x 128 steps, 4 epochs x 4
minibatches) with its discount driven by a gammarl schedule. What changes from CleanRL's file:

- `schedule = gammarl.discount.make(args.discount, ...)`; each update learns at
  `schedule.gamma` instead of the constant `args.gamma`;
- where the schedule compares discounts (the paper's adaptive rule), two probe critics of
  their own (`probes`, one value network per discount in `schedule.probe_gammas`, sharing
  nothing with the agent) are trained on their own returns, and their advantages are what
  the schedule observes after every update (`discount_step`);
- the environments are gammarl's (`gammarl.VectorEnv`, Gymnasium's vector API with
  CleanRL's final_info), so neither gymnasium nor a download is needed.

    python3 examples/cleanrl/ppo_discount.py --discount adaptive --total-timesteps 100000

Needs torch (Debian: python3-torch). The discount step and the GAE are numpy functions,
tested without torch (tests/python/test_integrations.py).
"""
import argparse
import random
import time

import numpy as np

import gammarl

try:
    import torch
    import torch.nn as nn
    import torch.optim as optim
    from torch.distributions.categorical import Categorical
except ImportError:  # the numpy functions below still import (the tests use them)
    torch = None


def advantages(rewards, values, dones, next_value, next_done, gamma, lam):
    """CleanRL's GAE loop, through gammarl.discount.gae. CleanRL's dones[t] says the episode
    ended *before* step t (its obs is a new episode's first), gammarl's `ended[t]` that it
    ended *at* step t: shift by one. Returns (advantages, returns), (T, N)."""
    values = np.asarray(values, np.float32)
    ended = np.concatenate([np.asarray(dones[1:]), np.asarray(next_done)[None]]).astype(bool)
    next_values = np.concatenate([values[1:], np.asarray(next_value, np.float32)[None]])
    adv, ret, _ = gammarl.discount.gae(rewards, values, next_values, ended, ended, gamma, lam)
    return adv, ret


def discount_step(schedule, advantages_lo, advantages_hi, td_error_sq, env_steps):
    """After an update: tell the schedule what the probes measured, return the next gamma."""
    schedule.observe(advantage_lo=float(np.mean(advantages_lo)),
                     advantage_hi=float(np.mean(advantages_hi)),
                     td_error_sq=float(td_error_sq), env_steps=int(env_steps),
                     samples_lo=advantages_lo, samples_hi=advantages_hi)
    return schedule.gamma


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--env-id", default="CartPole-v1")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--total-timesteps", type=int, default=500000)
    p.add_argument("--learning-rate", type=float, default=2.5e-4)
    p.add_argument("--num-envs", type=int, default=4)
    p.add_argument("--num-steps", type=int, default=128)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--num-minibatches", type=int, default=4)
    p.add_argument("--update-epochs", type=int, default=4)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--discount", default="adaptive",
                   help="fixed, progressive, adaptive, bandit or meta: gammarl.discount.make(kind)")
    p.add_argument("--discount-set", nargs="*", default=[],
                   help="schedule fields, key=value (e.g. gamma_lo=0.6 step=0.02)")
    args = p.parse_args()
    args.batch_size = args.num_envs * args.num_steps
    args.minibatch_size = args.batch_size // args.num_minibatches
    return args


def layer_init(layer, std=np.sqrt(2), bias_const=0.0):
    torch.nn.init.orthogonal_(layer.weight, std)
    torch.nn.init.constant_(layer.bias, bias_const)
    return layer


def value_net(obs_size):
    return nn.Sequential(layer_init(nn.Linear(obs_size, 64)), nn.Tanh(),
                         layer_init(nn.Linear(64, 64)), nn.Tanh(), layer_init(nn.Linear(64, 1), std=1.0))


def main():
    args = parse_args()
    if torch is None:
        raise SystemExit("ppo_discount.py needs torch (Debian: apt-get install python3-torch)")
    fields = {}
    for text in args.discount_set:
        key, _, value = text.partition("=")
        fields[key] = float(value) if value.replace(".", "", 1).replace("e-", "", 1).isdigit() else value
    schedule = gammarl.discount.make(args.discount, **fields)
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)

    envs = gammarl.VectorEnv(args.env_id, num_envs=args.num_envs, seed=args.seed)
    obs_size = int(np.prod(envs.single_observation_space.shape))
    n_actions = envs.single_action_space.n
    actor = nn.Sequential(layer_init(nn.Linear(obs_size, 64)), nn.Tanh(), layer_init(nn.Linear(64, 64)),
                          nn.Tanh(), layer_init(nn.Linear(64, n_actions), std=0.01))
    critic = value_net(obs_size)
    optimizer = optim.Adam(list(actor.parameters()) + list(critic.parameters()), lr=args.learning_rate, eps=1e-5)
    probe_gammas = list(schedule.probe_gammas)
    probes = [value_net(obs_size) for _ in probe_gammas]
    probe_optim = [optim.Adam(p.parameters(), lr=args.learning_rate, eps=1e-5) for p in probes]

    T, N = args.num_steps, args.num_envs
    obs = torch.zeros((T, N, obs_size))
    actions, logprobs = torch.zeros((T, N)), torch.zeros((T, N))
    rewards, dones, values = np.zeros((T, N), np.float32), np.zeros((T, N), np.float32), torch.zeros((T, N))
    global_step, start = 0, time.time()
    next_obs = torch.tensor(envs.reset(seed=args.seed)[0]).reshape(N, -1)
    next_done = np.zeros(N, np.float32)
    returns_seen = []
    num_updates = args.total_timesteps // args.batch_size
    for update in range(1, num_updates + 1):
        frac = 1.0 - (update - 1.0) / num_updates
        optimizer.param_groups[0]["lr"] = frac * args.learning_rate
        gamma = schedule.gamma
        for step in range(T):
            global_step += N
            obs[step], dones[step] = next_obs, next_done
            with torch.no_grad():
                logits = actor(next_obs)
                dist = Categorical(logits=logits)
                action = dist.sample()
                values[step] = critic(next_obs).flatten()
            actions[step], logprobs[step] = action, dist.log_prob(action)
            o, reward, terminated, truncated, infos = envs.step(action.numpy())
            rewards[step] = reward
            next_done = (terminated | truncated).astype(np.float32)
            next_obs = torch.tensor(o).reshape(N, -1)
            if "final_info" in infos:  # CleanRL's logging loop
                for info in infos["final_info"]:
                    if info and "episode" in info:
                        returns_seen.append(float(info["episode"]["r"]))
        with torch.no_grad():
            next_value = critic(next_obs).flatten().numpy()
            adv, ret = advantages(rewards, values.numpy(), dones, next_value, next_done, gamma, args.gae_lambda)
            probe_values = [p(obs.reshape(T * N, -1)).reshape(T, N).numpy() for p in probes]
            probe_next = [p(next_obs).flatten().numpy() for p in probes]
        probe_out = [advantages(rewards, v, dones, nv, next_done, g, args.gae_lambda)
                     for v, nv, g in zip(probe_values, probe_next, probe_gammas)]

        b_obs, b_actions, b_logprobs = obs.reshape(T * N, -1), actions.reshape(-1), logprobs.reshape(-1)
        b_adv, b_ret = torch.tensor(adv).reshape(-1), torch.tensor(ret).reshape(-1)
        b_values = values.reshape(-1)
        b_probe_ret = [torch.tensor(r).reshape(-1) for _, r in probe_out]
        inds = np.arange(args.batch_size)
        for _ in range(args.update_epochs):
            np.random.shuffle(inds)
            for s in range(0, args.batch_size, args.minibatch_size):
                mb = inds[s:s + args.minibatch_size]
                dist = Categorical(logits=actor(b_obs[mb]))
                ratio = (dist.log_prob(b_actions[mb].long()) - b_logprobs[mb]).exp()
                mb_adv = (b_adv[mb] - b_adv[mb].mean()) / (b_adv[mb].std() + 1e-8)
                pg_loss = torch.max(-mb_adv * ratio, -mb_adv * torch.clamp(ratio, 1 - args.clip_coef, 1 + args.clip_coef)).mean()
                new_value = critic(b_obs[mb]).flatten()
                v_clipped = b_values[mb] + torch.clamp(new_value - b_values[mb], -args.clip_coef, args.clip_coef)
                v_loss = 0.5 * torch.max((new_value - b_ret[mb]) ** 2, (v_clipped - b_ret[mb]) ** 2).mean()
                loss = pg_loss - args.ent_coef * dist.entropy().mean() + v_loss * args.vf_coef
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(list(actor.parameters()) + list(critic.parameters()), args.max_grad_norm)
                optimizer.step()
                for p, opt, r in zip(probes, probe_optim, b_probe_ret):  # the probes fit their own returns
                    p_loss = 0.5 * ((p(b_obs[mb]).flatten() - r[mb]) ** 2).mean()
                    opt.zero_grad()
                    p_loss.backward()
                    nn.utils.clip_grad_norm_(p.parameters(), args.max_grad_norm)
                    opt.step()
        if probe_gammas:
            td = float(np.mean((probe_out[0][1] - probe_values[0]) ** 2))
            discount_step(schedule, probe_out[0][0].ravel(), probe_out[-1][0].ravel(), td, global_step)
        else:
            schedule.observe(env_steps=global_step)
        if update % 10 == 0 or update == num_updates:
            recent = np.mean(returns_seen[-20:]) if returns_seen else float("nan")
            print(f"update {update}/{num_updates} step {global_step} return(last 20) {recent:.1f} "
                  f"gamma {gamma:.4f} -> {schedule.gamma:.4f}{' (frozen)' if schedule.frozen else ''} "
                  f"SPS {int(global_step / (time.time() - start))}", flush=True)


if __name__ == "__main__":
    main()
