"""scripts/plot_report.py: a strategy whose curve is identical to one drawn before (frozen-control
when adaptive ends at a fixed gamma's value: both train the same bytes) is dashed and named as
such in the legend, so that it does not vanish under the other; distinct curves are not."""
import os
import re
import subprocess
import sys

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "plot_report.py")


def legend_texts(svg_path):
    with open(svg_path) as f:
        return re.findall(r"<!-- (.*?) -->", f.read())


def test_identical_curves_are_named_and_distinct_ones_are_not(tmp_path):
    with open(tmp_path / "curves.csv", "w") as f:
        f.write("strategy,episode,mean,lo,hi,runs\n")
        for strategy, offset in (("fixed-0.99", 0.0), ("adaptive", 0.25), ("frozen-control", 0.0)):
            for episode in range(1, 6):
                mean = 0.1 * episode + offset
                f.write(f"{strategy},{episode},{mean},{mean - 0.05},{mean + 0.05},3\n")
    with open(tmp_path / "gamma.csv", "w") as f:
        f.write("strategy,env_steps,gamma,gamma_hi\n")
        for strategy in ("fixed-0.99", "adaptive", "frozen-control"):
            for step in range(1, 6):
                gamma = 0.5 + 0.1 * step if strategy == "adaptive" else 0.99
                hi = "0.99" if strategy == "adaptive" else ""
                f.write(f"{strategy},{step * 1000},{gamma},{hi}\n")
    subprocess.run([sys.executable, SCRIPT, str(tmp_path), "--title", "t", "--ylabel", "y"], check=True)

    curve = legend_texts(tmp_path / "curve.svg")
    assert "frozen-control (n=3), the same curve as fixed-0.99" in curve
    assert "adaptive (n=3)" in curve and "fixed-0.99 (n=3)" in curve
    assert not any("adaptive" in t and "the same" in t for t in curve)

    gamma = legend_texts(tmp_path / "gamma.svg")
    assert "frozen-control, the same as fixed-0.99" in gamma
    assert "adaptive" in gamma and not any(t.startswith("adaptive,") for t in gamma)
