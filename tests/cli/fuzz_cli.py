#!/usr/bin/env python3
"""Bounded fuzz test of the command line (docs/reliability.md): mutated run configs and
mutated Tetris recordings through `gammarl train` and `gammarl play --replay`; mutated sweep
files through `gammarl sweep --dry-run` (and --status, --slurm --dry-run); and damaged copies
of a real tiny sweep's output folder through `gammarl report` and `gammarl sweep --status`.

Every call must end by itself with exit code 0 or 2 (3, diverged, is allowed for a config
that trains), never by a signal or an abort; an error is exactly one line on stderr. A
report of a damaged folder errs or reports (skipping what it cannot use), and writes
nothing outside its --out.

    fuzz_cli.py GAMMARL_BINARY CONFIG_DIR WORK_DIR [--seconds 60] [--seed 1]
                [--kinds print,train,replay,sweep,report]
"""
import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import time

TOKENS = ["-1", "0", "1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", '"x"', "''",
          "[]", "[0]", "[-5, 3]", "true", "99999999999999999999", "0.5", '"\\u0000"',
          '"a\\"b"', "{}", '"ppo"', '"sac"', '"tetris"', '"reach-episodic"', "1000000000"]
# Values a sweep file or record may meet: strategy and folder names, seed lists, overrides.
SWEEP_TOKENS = TOKENS + ['"fixed-0.9"', '"fixed-1"', '"adaptive"', '"frozen-control"',
                         '"progressive"', '"../x"', '"a/b"', '"/"', '"."', '"a\\nb"',
                         '["fixed-0.5", "fixed-0.5"]', '["frozen-control"]', '["../.."]',
                         "[1, 1]", "[-1]", '["1"]', "[1.5]", "[18446744073709551615]",
                         '"return"', '"lines_cleared"', '"ratio-last-10"', '["x"]',
                         '["run.total_steps=0"]', '["discount.kind=bogus"]', '"/nonexistent.toml"',
                         '"../ppo/cartpole.toml"', "{set = []}", "[[1]]"]
# Cells of a damaged CSV.
CELLS = ["", "abc", "nan", "inf", "-inf", "1e999", "-1e999", "1e-320", "5x", "0x10", " 1", "+1",
         "99999999999999999999", "-0", "1,2", '"q"', "\x00", "\xff", "1e", ".", "-", "0.9.9"]
STRATEGIES = ["fixed-0.9", "adaptive"]  # of the tiny sweep the reports read
SEEDS = [1, 2]


def mutate(text, rng, tokens=TOKENS):
    lines = text.split("\n")
    kind = rng.randrange(7)
    i = rng.randrange(len(lines))
    if kind == 0:  # a value replaced
        if " = " in lines[i]:
            key = lines[i].split(" = ", 1)[0]
            lines[i] = f"{key} = {rng.choice(tokens)}"
    elif kind == 1:  # a line deleted
        del lines[i]
    elif kind == 2:  # a line duplicated
        lines.insert(i, lines[i])
    elif kind == 3:  # a byte changed
        flat = "\n".join(lines)
        if not flat:
            return flat
        j = rng.randrange(len(flat))
        return flat[:j] + chr(rng.choice([0, 7, 9, 10, 13, 34, 39, 61, 91, 93, 35, 255])) + flat[j + 1:]
    elif kind == 4:  # truncated
        flat = "\n".join(lines)
        return flat[: rng.randrange(len(flat))] if flat else flat
    elif kind == 5:  # an unknown field
        lines.insert(i, f"fuzz_{rng.randrange(100)} = {rng.choice(tokens)}")
    else:  # two mutations
        return mutate(mutate(text, rng, tokens), rng, tokens)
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
    # Warnings (a damaged run left out of a report) may come before the one line of an error.
    lines = [l for l in err.split("\n")[:-1] if not l.startswith("gammarl: warning: ")]
    if p.returncode != 0 and (len(lines) != 1 or not err.endswith("\n")):
        return f"a {len(lines)}-line error (exit {p.returncode}): {' '.join(cmd)}\n{err[-2000:]}"
    log.append(p.returncode)
    return None


# A tiny sweep file: two strategies of the real sweep the reports read, and what a mutation
# of it can reach (frozen-control, a strategy of the file's own, a second scale).
def tiny_sweep(config):
    return f"""[sweep]
name = "tiny"
config = "{config}"
strategies = ["fixed-0.9", "adaptive"]
seeds = [1, 2]
metric = "return"
curve = "per-episode"
set = ["run.env_threads=1", "discount.warmup=2"]

[scale.quick]
set = ["run.total_steps=1024"]

[scale.paper]
set = ["run.total_steps=4096"]
"""


def sweep_case_text(bases, rng):
    """A mutated sweep file, and one of the scales its base defines."""
    text = rng.choice(bases)
    if rng.random() < 0.3:  # a strategy of the file's own and frozen-control, to be mutated
        text = text.replace('strategies = ["fixed-0.9", "adaptive"]',
                            'strategies = ["fixed-0.9", "adaptive", "frozen-control", "z2"]')
        text += '\n[strategy.z2]\nset = ["discount.kind=adaptive", "discount.min_z=2"]\n'
    scales = re.findall(r"^\[scale\.([a-z]+)\]", text, re.M)
    # A third of the files get one value replaced only: more of them are valid plans.
    if rng.random() < 0.3:
        lines = text.split("\n")
        values = [i for i, line in enumerate(lines) if " = " in line]
        i = rng.choice(values)
        lines[i] = f"{lines[i].split(' = ', 1)[0]} = {rng.choice(SWEEP_TOKENS)}"
        return "\n".join(lines), rng.choice(scales)
    return mutate(text, rng, SWEEP_TOKENS), rng.choice(scales)


def sweep_args(rng, scale):
    extra = rng.choice([[]] * 4 + [
        ["--status"], ["--status", "--json"], ["--slurm"], ["--run-index", "3"],
        ["--seeds", rng.choice(["1-3", "2,1", "0", "1,1", "3-1", "", "-1", "x", "1-99999999999"])],
        ["--shard", rng.choice(["1/2", "2/2", "0/2", "3/2", "x", "1/0"])]])
    return ["--scale", scale if rng.random() < 0.9 else "bogus"] + extra


def read_text(path):
    with open(path, encoding="utf-8", errors="surrogateescape") as f:
        return f.read()


def write_text(path, text):
    with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
        f.write(text)


def damage_csv(text, rng):
    lines = text.split("\n")
    kind = rng.randrange(4)
    if kind == 0 and lines:  # a wrong header: a column dropped, renamed, duplicated or moved
        header = lines[0].split(",")
        j = rng.randrange(len(header))
        how = rng.randrange(4)
        if how == 0:
            del header[j]
        elif how == 1:
            header[j] = rng.choice(["fuzz", "", "return ", "Return", "gamma"])
        elif how == 2:
            header.insert(j, header[j])
        else:
            header.insert(rng.randrange(len(header) + 1), header.pop(j))
        lines[0] = ",".join(header)
    elif kind == 1 and len(lines) > 1:  # a cell replaced
        i = rng.randrange(1, len(lines))
        cells = lines[i].split(",")
        cells[rng.randrange(len(cells))] = rng.choice(CELLS)
        lines[i] = ",".join(cells)
    elif kind == 2:  # a row of hostile cells, of the header's length or not
        width = lines[0].count(",") + 1 + rng.choice([0, 0, 0, -1, 1])
        lines.insert(rng.randrange(1, len(lines) + 1),
                     ",".join(rng.choice(CELLS) for _ in range(max(width, 1))))
    else:  # lines deleted, duplicated, bytes changed (the config mutations)
        return mutate(text, rng)
    return "\n".join(lines)


def damage(root, rng):
    """One random damage to a copy of a sweep's output folder; returns what it did."""
    files = sorted(os.path.join(d, f) for d, _, fs in os.walk(root) for f in fs)
    # Mostly what the report reads; config.toml, train.log and timing.csv too.
    read = [f for f in files if os.path.basename(f) in
            ("episodes.csv", "updates.csv", "summary.toml", "sweep.toml")]
    if not files:
        return "nothing left to damage"
    path = rng.choice(read if read and rng.random() < 0.8 else files)
    name = os.path.relpath(path, root)
    kind = rng.randrange(10)
    if kind == 0:
        data = open(path, "rb").read()
        open(path, "wb").write(data[: rng.randrange(len(data) + 1)])
        return f"{name} truncated"
    if kind == 1:
        data = bytearray(open(path, "rb").read())
        if data:
            data[rng.randrange(len(data))] = rng.randrange(256)
        open(path, "wb").write(bytes(data))
        return f"{name}: a byte changed"
    if kind == 2:
        os.remove(path)
        return f"{name} deleted"
    if kind == 3:
        open(path, "wb").write(bytes(rng.randrange(256) for _ in range(rng.randrange(400))))
        return f"{name}: binary garbage"
    if kind == 4:
        open(path, "wb").close()
        return f"{name} emptied"
    if kind == 5:
        os.remove(path)
        os.makedirs(path)
        return f"{name} is a folder"
    if kind == 6:  # a run or a strategy deleted
        target = os.path.dirname(path)
        if rng.random() < 0.3:
            target = os.path.dirname(target)
        if os.path.commonpath([target, root]) == root and target != root:
            shutil.rmtree(target)
            return f"{os.path.relpath(target, root)}/ deleted"
    text = read_text(path)
    if path.endswith(".csv"):
        write_text(path, damage_csv(text, rng))
    else:
        write_text(path, mutate(text, rng, SWEEP_TOKENS))
    return f"{name} mutated"


def entries(folder):
    return sorted(os.listdir(folder)) if os.path.isdir(folder) else []


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("configs")
    ap.add_argument("work")
    ap.add_argument("--seconds", type=float, default=60)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--kinds", default="print,train,replay,sweep,report")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    kinds = a.kinds.split(",")
    a.work = os.path.abspath(a.work)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    started = time.monotonic()
    bases = [open(os.path.join(a.configs, p)).read()
             for p in ("ppo/cartpole.toml", "sac/pendulum.toml", "ppo/tetris.toml")]
    game = os.path.join(a.work, "game.toml")
    subprocess.run([a.binary, "play", "tetris", "--agent", "heuristic", "--episodes", "1",
                    "--set", "max_pieces=30", "--record", game], check=True,
                   capture_output=True)
    recording = open(game).read()
    configs = os.path.abspath(a.configs)
    sweep_bases = [tiny_sweep(os.path.join(configs, "ppo/cartpole.toml"))]
    paper = os.path.join(configs, "paper")
    for p in sorted(os.listdir(paper)):  # the paper's sweeps, their configs found from anywhere
        sweep_bases.append(read_text(os.path.join(paper, p)).replace('"../', f'"{configs}/'))
    # The real tiny sweep (4 CartPole runs of 1024 steps) whose damaged copies are reported.
    pristine = os.path.join(a.work, "tiny_sweep")
    if "report" in kinds:
        spec = os.path.join(a.work, "tiny.toml")
        write_text(spec, sweep_bases[0])
        subprocess.run([a.binary, "sweep", spec, "--out", pristine, "--jobs", "2"], check=True,
                       capture_output=True)
        for d, dirs, _ in os.walk(pristine):  # the report reads no checkpoint
            if "checkpoints" in dirs:
                shutil.rmtree(os.path.join(d, "checkpoints"))
                dirs.remove("checkpoints")
    print(f"setup: {time.monotonic() - started:.1f} s")
    deadline = time.monotonic() + a.seconds
    failures, calls = [], 0
    codes = {k: [] for k in kinds}
    seconds = {k: 0.0 for k in kinds}
    # Most calls take ~0.6 s (loading LibTorch), a training or a report with figures 1-3 s: the
    # sweep and report calls get about 40% of the time.
    weights = {"print": 3, "train": 1, "replay": 2, "sweep": 2, "report": 2}
    choices = [k for k in kinds for _ in range(weights[k])]
    while time.monotonic() < deadline and len(failures) < 5:
        calls += 1
        kind = rng.choice(choices)
        call_start = time.monotonic()
        path = os.path.join(a.work, f"case{calls}.toml")
        if kind == "replay":
            with open(path, "w", errors="surrogateescape") as f:
                f.write(mutate(recording, rng))
            cmd = [a.binary, "play", "tetris", "--replay", path]
            allowed = {0, 2}
        elif kind == "sweep":  # only plans and status: nothing trains
            text, scale = sweep_case_text(sweep_bases, rng)
            write_text(path, text)
            out = pristine if "report" in kinds and rng.random() < 0.3 else os.path.join(
                a.work, f"sweep{calls}")
            cmd = [a.binary, "sweep", path, "--out", out] + sweep_args(rng, scale)
            if "--status" not in cmd:
                cmd.append("--dry-run")
            allowed = {0, 2}
        elif kind == "report":
            case = os.path.join(a.work, f"report{calls}")
            folder = os.path.join(case, "sweep")
            shutil.copytree(pristine, folder)
            done = [damage(folder, rng) for _ in range(rng.choice([1, 1, 2, 3]))]
            figures = rng.random() < 0.1
            cmd = [a.binary, "report", folder, "--out", os.path.join(folder, "report")]
            if not figures:
                cmd.append("--no-figures")
            before = [entries(folder) + ["report"], entries(case), entries(a.work)]
            problem = check(cmd, {0, 2}, codes[kind], a.work)
            after = [sorted(set(entries(folder)) | {"report"}), entries(case), entries(a.work)]
            if not problem and after != [sorted(before[0]), before[1], before[2]]:
                problem = f"wrote outside its --out: {after} (before: {before}): {' '.join(cmd)}"
            if not problem and rng.random() < 0.5:  # the sweep's view of the damaged folder
                cmd = [a.binary, "sweep", os.path.join(a.work, "tiny.toml"), "--out", folder,
                       rng.choice(["--status", "--dry-run"])]
                problem = check(cmd, {0, 2}, [], a.work)
            if problem:
                failures.append(f"case {calls} ({'; '.join(done)}): {problem}")
            else:
                shutil.rmtree(case)
            seconds[kind] += time.monotonic() - call_start
            continue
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
        seconds[kind] += time.monotonic() - call_start
        if problem:
            failures.append(f"case {calls} ({path}): {problem}")
    summary = ", ".join(f"{k}: {len(v)} ok ({sum(1 for c in v if c == 0)} exit 0, "
                        f"{seconds[k]:.0f} s)" for k, v in codes.items())
    print(f"{calls} calls in {a.seconds:.0f} s, seed {a.seed}; {summary}")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
