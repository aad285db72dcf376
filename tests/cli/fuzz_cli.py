#!/usr/bin/env python3
"""Bounded fuzz test of the command line (docs/reliability.md): mutated run configs and
mutated Tetris recordings through `gammarl train` and `gammarl play --replay`.

Every call must end by itself with exit code 0 or 2 (3, diverged, is allowed for a config
that trains), never by a signal or an abort; an error is exactly one line on stderr.

    fuzz_cli.py GAMMARL_BINARY CONFIG_DIR WORK_DIR [--seconds 60] [--seed 1]
"""
import argparse
import os
import random
import shutil
import subprocess
import sys
import time

TOKENS = ["-1", "0", "1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", '"x"', "''",
          "[]", "[0]", "[-5, 3]", "true", "99999999999999999999", "0.5", '"\\u0000"',
          '"a\\"b"', "{}", '"ppo"', '"sac"', '"tetris"', '"reach-episodic"', "1000000000"]


def mutate(text, rng):
    lines = text.split("\n")
    kind = rng.randrange(7)
    i = rng.randrange(len(lines))
    if kind == 0:  # a value replaced
        if " = " in lines[i]:
            key = lines[i].split(" = ", 1)[0]
            lines[i] = f"{key} = {rng.choice(TOKENS)}"
    elif kind == 1:  # a line deleted
        del lines[i]
    elif kind == 2:  # a line duplicated
        lines.insert(i, lines[i])
    elif kind == 3:  # a byte changed
        flat = "\n".join(lines)
        j = rng.randrange(len(flat))
        return flat[:j] + chr(rng.choice([0, 7, 9, 10, 13, 34, 39, 61, 91, 93, 35, 255])) + flat[j + 1:]
    elif kind == 4:  # truncated
        flat = "\n".join(lines)
        return flat[: rng.randrange(len(flat))]
    elif kind == 5:  # an unknown field
        lines.insert(i, f"fuzz_{rng.randrange(100)} = {rng.choice(TOKENS)}")
    else:  # two mutations
        return mutate(mutate(text, rng), rng)
    return "\n".join(lines)


def check(cmd, allowed, log, cwd):
    try:
        p = subprocess.run(cmd, cwd=cwd, stdin=subprocess.DEVNULL, capture_output=True,
                           timeout=60)
    except subprocess.TimeoutExpired:
        return f"hung (60 s): {' '.join(cmd)}"
    err = p.stderr.decode(errors="replace")
    if p.returncode < 0:
        return f"killed by signal {-p.returncode}: {' '.join(cmd)}\n{err[-2000:]}"
    if p.returncode not in allowed:
        return f"exit {p.returncode}: {' '.join(cmd)}\n{err[-2000:]}"
    if p.returncode != 0 and err.count("\n") != 1:
        return f"a {err.count(chr(10))}-line error (exit {p.returncode}): {' '.join(cmd)}\n{err[-2000:]}"
    log.append(p.returncode)
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("configs")
    ap.add_argument("work")
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    bases = [open(os.path.join(a.configs, p)).read()
             for p in ("ppo/cartpole.toml", "sac/pendulum.toml", "ppo/tetris.toml")]
    game = os.path.join(a.work, "game.toml")
    subprocess.run([a.binary, "play", "tetris", "--agent", "heuristic", "--episodes", "1",
                    "--set", "max_pieces=30", "--record", game], check=True,
                   capture_output=True)
    recording = open(game).read()
    deadline = time.monotonic() + a.seconds
    failures, codes, calls = [], {"print": [], "train": [], "replay": []}, 0
    while time.monotonic() < deadline and len(failures) < 5:
        calls += 1
        kind = rng.choice(["print", "print", "train", "replay"])
        path = os.path.join(a.work, f"case{calls}.toml")
        if kind == "replay":
            with open(path, "w", errors="surrogateescape") as f:
                f.write(mutate(recording, rng))
            cmd = [a.binary, "play", "tetris", "--replay", path]
            allowed = {0, 2}
        else:
            # Trainings start from CartPole or Pendulum (seconds each), printing from any.
            base = rng.choice(bases if kind == "print" else bases[:2])
            text = mutate(base, rng)
            with open(path, "w", errors="surrogateescape") as f:
                f.write(text)
            if kind == "print":
                cmd = [a.binary, "train", "--config", path, "--print-config"]
                allowed = {0, 2}
            else:  # a short training: validation that only the learner or the env does
                cmd = [a.binary, "train", "--config", path, "--quiet", "--out",
                       os.path.join(a.work, f"run{calls}"), "--set", "run.total_steps=64",
                       "--set", "run.checkpoint_every=1", "--set", "run.keep_checkpoints=1"]
                if base is bases[1] and 'algo = "sac"' in text:  # one short iteration
                    cmd += ["--set", "sac.adapt_every=64", "--set", "sac.learning_starts=32"]
                allowed = {0, 2, 3}
        problem = check(cmd, allowed, codes[kind], a.work)
        if problem:
            failures.append(f"case {calls} ({path}): {problem}")
    summary = ", ".join(f"{k}: {len(v)} ok ({sum(1 for c in v if c == 0)} exit 0)"
                        for k, v in codes.items())
    print(f"{calls} calls in {a.seconds:.0f} s, seed {a.seed}; {summary}")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
