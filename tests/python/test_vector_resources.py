"""A VectorEnv too big for the machine, or with absurd thread counts, is refused before anything
is built: a ValueError naming the argument, as the command line refuses run.num_envs
(gammarl/train/resources.cpp is the one rule for both)."""
import os
import subprocess
import sys

import pytest

import gammarl

# Run in a child whose data segment may grow by at most 2 GiB, so that code which builds the
# environments anyway fails there quickly instead of filling this machine's memory.
_CHILD = """
import resource, time
import gammarl
def kib(field):
    with open("/proc/self/status") as f:
        return next(int(l.split()[1]) for l in f if l.startswith(field + ":"))
resource.setrlimit(resource.RLIMIT_DATA, ((kib("VmData") << 10) + (2 << 30), resource.RLIM_INFINITY))
resident = kib("VmRSS")
start = time.monotonic()
try:
    gammarl.VectorEnv("tetris", num_envs=10**7, threads=2)
    print("accepted")
except BaseException as e:
    print(f"{'ValueError' if isinstance(e, ValueError) else type(e).__name__}: {e}")
print(f"seconds {time.monotonic() - start:.3f}")
print(f"grew_mib {(kib('VmRSS') - resident) >> 10}")
"""


def test_ten_million_environments_are_refused_before_they_are_built():
    child = subprocess.run([sys.executable, "-c", _CHILD], capture_output=True, text=True,
                           timeout=60, env=os.environ)
    lines = child.stdout.splitlines()
    assert child.returncode == 0 and len(lines) == 3, (child.returncode, child.stdout, child.stderr[-2000:])
    outcome, seconds, grew = lines[0], float(lines[1].split()[1]), int(lines[2].split()[1])
    assert outcome.startswith("ValueError: num_envs = 10000000 asks for about "), outcome
    assert "per tetris environment" in outcome and "is available: lower num_envs" in outcome, outcome
    assert seconds < 2.0, outcome
    assert grew < 256, f"{grew} MiB allocated before the refusal"


@pytest.mark.parametrize("num_envs", [0, -3])
def test_fewer_than_one_environment_is_refused_by_name(num_envs):
    with pytest.raises(ValueError, match=f"num_envs = {num_envs} is invalid"):
        gammarl.VectorEnv("CartPole-v1", num_envs=num_envs)


@pytest.mark.parametrize("what", ["num_envs", "threads"])
def test_counts_beyond_64_bits_are_a_value_error(what):
    with pytest.raises(ValueError, match=f"{what} = {2**63} is invalid"):
        gammarl.VectorEnv("CartPole-v1", **{"num_envs": 2, what: 2**63})


# (not 10**6 or so: code without the check would start that many threads here)
@pytest.mark.parametrize("threads", [4 * os.cpu_count() + 1, 2**40])
def test_thread_counts_beyond_the_machine_are_refused_by_name(threads):
    with pytest.raises(ValueError, match=f"threads = {threads} is invalid: expected at most "
                                         f"{4 * os.cpu_count()} \\(4 x the {os.cpu_count()} cores"):
        gammarl.VectorEnv("CartPole-v1", num_envs=2, threads=threads)


def test_a_bad_name_is_reported_before_the_size():
    with pytest.raises(ValueError, match="no-such-env"):
        gammarl.VectorEnv("no-such-env", num_envs=10**7)


def test_sizes_that_fit_are_built():
    vec = gammarl.VectorEnv("tetris", num_envs=256, threads=os.cpu_count())
    obs, _ = vec.reset(seed=0)
    assert obs.shape[0] == 256
