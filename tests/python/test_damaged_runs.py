"""read_run on damaged run folders: a file that is not what the trainer writes (binary bytes, a
wrong header, a cell that is not a number, a config that is not text) is a ValueError naming
the file and what is wrong, never a raw decoding error or silently wrong arrays."""
import os
import random
import re
import shutil

import pytest

import gammarl

REQUIRED = {"episodes": "episode,env_steps,env,return,length,terminated",
            "updates": "update,env_steps,episodes",
            "timing": "update,env_steps,wall_s,steps_per_s"}


@pytest.fixture(scope="module")
def trained(tmp_path_factory, source_dir):
    config = os.path.join(source_dir, "tests", "fixtures", "tiny_ppo_cartpole.toml")
    out = tmp_path_factory.mktemp("damaged") / "run"
    gammarl.train(config=config, overrides={"run.total_steps": 512}, out=str(out))
    return out


@pytest.fixture
def run(trained, tmp_path):
    copy = tmp_path / "run"
    shutil.copytree(trained, copy)
    return copy


def _header(path):
    with open(path) as f:
        return f.readline().rstrip("\n")


def test_the_trainers_files_have_the_required_columns(run):
    for name, columns in REQUIRED.items():
        assert _header(run / f"{name}.csv").startswith(columns + ","
                                                       if name != "timing" else columns)
    assert len(gammarl.read_run(str(run))["updates"]["update"]) == 4


@pytest.mark.parametrize("name", sorted(REQUIRED))
def test_a_binary_csv_is_refused_naming_the_file(run, name):
    path = run / f"{name}.csv"
    path.write_bytes(random.Random(name).randbytes(4096))
    with pytest.raises(ValueError, match=re.escape(f"'{path}' is not a gammarl CSV: it is not UTF-8 text")):
        gammarl.read_run(str(run))


def test_nul_bytes_in_a_csv_are_refused(run):
    path = run / "updates.csv"
    path.write_bytes(path.read_bytes()[:-40] + b"\0" * 39 + b"\n")
    with pytest.raises(ValueError, match=re.escape(f"'{path}' is not a gammarl CSV: ")):
        gammarl.read_run(str(run))


@pytest.mark.parametrize("name,header", [("episodes", "episode,env,env_steps,return,length,terminated,gamma"),
                                         ("updates", "update,env_steps"),
                                         ("timing", "wall_s,update,env_steps,steps_per_s"),
                                         ("episodes", "a,b,c")])
def test_a_csv_with_a_wrong_header_is_refused_naming_the_columns(run, name, header):
    path = run / f"{name}.csv"
    rows = path.read_text().splitlines()[1:]
    path.write_text("\n".join([header] + rows) + "\n")
    with pytest.raises(ValueError) as error:
        gammarl.read_run(str(run))
    message = str(error.value)
    assert message.startswith(f"'{path}' is not a gammarl CSV: "), message
    assert f"its header should start with {REQUIRED[name]}" in message, message
    assert f"found {header}" in message, message


def test_a_cell_that_is_not_a_number_is_refused_naming_line_and_column(run):
    path = run / "updates.csv"
    lines = path.read_text().splitlines()
    cells = lines[2].split(",")
    cells[1] = "12x4"
    lines[2] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=re.escape(f"'{path}' is not a gammarl CSV: line 3, column "
                                                   "'env_steps': '12x4' is not a number")):
        gammarl.read_run(str(run))


def test_a_short_row_before_the_last_line_is_refused(run):
    path = run / "episodes.csv"
    lines = path.read_text().splitlines()
    lines[2] = ",".join(lines[2].split(",")[:3])
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(ValueError, match=re.escape(f"'{path}' is not a gammarl CSV: line 3 has 3 "
                                                   "values, the header")):
        gammarl.read_run(str(run))


def test_a_last_row_cut_mid_number_is_left_out(run):
    path = run / "episodes.csv"
    text = path.read_text()
    whole = gammarl.read_run(str(run))["episodes"]
    last = text.splitlines()[-1]
    assert re.search(r",0\.\d+$", last), last  # ends with gamma
    path.write_text(text + last[:-2])  # all its values, the last one (gamma) cut short
    episodes = gammarl.read_run(str(run))["episodes"]
    assert len(episodes["episode"]) == len(whole["episode"])


def test_an_empty_csv_of_a_starting_run_reads_as_no_rows(run):
    (run / "timing.csv").write_text("")
    assert gammarl.read_run(str(run))["timing"] == {}


@pytest.mark.parametrize("name", ["config.toml", "summary.toml"])
def test_a_toml_file_that_is_not_text_is_refused_naming_it(run, name):
    path = run / name
    path.write_bytes(b"[run]\nenv = \"\xff\xfe\"\n")
    with pytest.raises(ValueError, match=re.escape(f"'{path}' is not a gammarl ") + ".*: it is not UTF-8 text"):
        gammarl.read_run(str(run))
