"""The verdict rules of scripts/claims.py as amended for issue 34, each on hand-computed seeds
that the rule before the amendment decided otherwise (its verdict in each test's comment).

Ten paired differences D = [-1, 3, 0, 4, -1, 3, 0, 4, -2, 2]: mean 1.2, sum of squared
deviations 45.6, sd sqrt(45.6 / 9) = 2.250926, se 0.711805; t(9): 0.95 quantile 1.833
(half-width of the 90% interval 1.304738), 0.975 quantile 2.262 (95%: 1.610103)."""
import importlib.util
import math
import os

import numpy as np
import pytest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "claims.py")
spec = importlib.util.spec_from_file_location("claims_rules", SCRIPT)
claims = importlib.util.module_from_spec(spec)
spec.loader.exec_module(claims)

D = np.array([-1, 3, 0, 4, -1, 3, 0, 4, -2, 2], float)
SE = math.sqrt(45.6 / 9) / math.sqrt(10)
REFERENCE = 5.0  # the best fixed gamma's final in every seed: margin 10% of 5 = 0.5


class FakeRun:
    """What Claims reads of a run: final(), early(), slope(third), gamma, frozen_at."""

    def __init__(self, final=math.nan, early=math.nan, slopes=(math.nan,) * 3, gamma=math.nan):
        self._final, self._early, self._slopes, self.gamma = final, early, slopes, gamma
        self.frozen_at, self.total_updates = None, 100

    def final(self):
        return self._final

    def early(self):
        return self._early

    def slope(self, third):
        return self._slopes[third]


def sweep(**finals):
    """strategy -> {seed: FakeRun} from per-seed finals (seeds 1-10); fixed_0_85 names
    fixed-0.85, frozen_control frozen-control."""
    return {name.replace("_", "-", 1).replace("_", "."): {s + 1: FakeRun(final=float(v)) for s, v in enumerate(values)}
            for name, values in finals.items()}


def test_the_hand_numbers():
    assert D.mean() == pytest.approx(1.2) and D.std(ddof=1) / math.sqrt(10) == pytest.approx(SE)
    assert claims.t_sf(1.833, 9) == pytest.approx(0.05, abs=1e-4)  # the T95 table's entry
    assert claims.t_sf(2.262, 9) == pytest.approx(0.025, abs=1e-4)
    assert claims.t_sf(-1.0, 1) == pytest.approx(0.75)  # Cauchy: 1/2 + atan(1)/pi
    assert claims.t_sf(1.0, 2) == pytest.approx((1 - 1 / math.sqrt(3)) / 2)  # t / sqrt(2 + t^2)


def test_ends_at_or_above_is_non_inferiority_so_far_better_passes():
    # adaptive - fixed-0.85 = D: 95% [-0.410, +2.810], 90% [-0.105, +2.505], margin +-0.5.
    # Old rule (TOST, or the 95% interval above 0): not inside +-0.5, touches 0 -> inconclusive.
    # Non-inferiority: t = (1.2 + 0.5) / se = 2.388 > 1.833, p = 0.0203 -> reproduced.
    c = claims.Claims(sweep(fixed_0_85=[REFERENCE] * 10, adaptive=REFERENCE + D), 0.1)
    c.non_inferior("adaptive ends at or above the best fixed", "adaptive", "fixed-0.85")
    row = c.adjust().rows[0]
    assert c.margin == pytest.approx(0.5)
    assert row.p_claim == pytest.approx(claims.t_sf(1.7 / SE, 9)) and row.p_claim == pytest.approx(0.0203, abs=5e-4)
    assert row.verdict == "reproduced (non-inferior)"
    # Worse: D - 3.5, 90% [-3.605, -0.995] below -0.5: t = (-2.3 + 0.5) / se = -2.529.
    c = claims.Claims(sweep(fixed_0_85=[REFERENCE] * 10, adaptive=REFERENCE + D - 3.5), 0.1)
    c.non_inferior("x", "adaptive", "fixed-0.85")
    assert c.adjust().rows[0].verdict == "not reproduced (worse)"


def test_a_one_sided_claim_is_tested_at_alpha_005():
    # adaptive - fixed-0.99 = D + 0.3: mean 1.5, t = 2.107; 95% [-0.110, +3.110] (old rule:
    # its lower end above 0 -> inconclusive); one-sided at 0.05: 90% [+0.195, ...] -> reproduced.
    c = claims.Claims(sweep(fixed_0_99=[REFERENCE] * 10, adaptive=REFERENCE + D + 0.3), 0.1)
    c.all_positive("adaptive ends above the 0.99 agent", [("adaptive", "fixed-0.99")])
    row = c.adjust().rows[0]
    assert row.p_claim == pytest.approx(claims.t_sf(1.5 / SE, 9))
    assert 0.025 < row.p_claim < 0.05
    assert row.verdict == "reproduced"


def test_differs_is_decided_at_the_same_alpha_as_equivalent():
    # frozen-control - adaptive = -(D + 0.8): mean -2.0; 95% [-3.610, -0.390] does not pass
    # -0.5 (old rule: inconclusive); 90% [-3.305, -0.695] does: |difference| > 0.5 one-sided at
    # 0.05, t = (-2.0 + 0.5) / se = -2.107 -> not reproduced (differs).
    c = claims.Claims(sweep(fixed_0_85=[REFERENCE] * 10, adaptive=[REFERENCE] * 10,
                            frozen_control=REFERENCE - D - 0.8), 0.1)
    c.equivalent("frozen-control equals adaptive", "frozen-control", "adaptive")
    row = c.adjust().rows[0]
    assert row.p_opposite == pytest.approx(claims.t_sf(1.5 / SE, 9))
    assert row.verdict == "not reproduced (differs)"
    # And equivalent by TOST at the same 0.05: the difference D / 10 (90% [-0.010, +0.250]).
    c = claims.Claims(sweep(fixed_0_85=[REFERENCE] * 10, adaptive=[REFERENCE] * 10,
                            frozen_control=REFERENCE + D / 10), 0.1)
    c.equivalent("x", "frozen-control", "adaptive")
    assert c.adjust().rows[0].verdict == "reproduced (equivalent)"


def test_near_a_discount_is_tost_at_alpha_005():
    # gamma = 0.75 + 0.035 (D - 1.2): mean 0.75, se 0.024913; 95% +-0.0564 reaches past the
    # band 0.75 +- 0.05 (old rule: inconclusive); 90% +-0.0457 lies inside -> reproduced.
    gammas = 0.75 + 0.035 * (D - 1.2)
    runs = {"fixed-0.75": {s: FakeRun(final=1.0) for s in range(1, 11)},
            "adaptive": {s + 1: FakeRun(gamma=g) for s, g in enumerate(gammas)}}
    c = claims.Claims(runs, 0.1)
    c.gamma_near("adaptive converges near 0.75", "adaptive", 0.75, 0.05)
    row = c.adjust().rows[0]
    assert row.p_claim == pytest.approx(claims.t_sf(0.05 / (0.035 * SE), 9))
    assert row.verdict == "reproduced"


def test_a_plateau_is_a_one_sided_test_at_alpha_005():
    # first third's slope 4 in every seed: a quarter is 1. Last third 1 - 0.1 (D + 0.3): mean
    # 0.85, se 0.0712, t = -2.107; 95% upper end 1.011 (old rule: inconclusive), 90% 0.943.
    runs = {"fixed-0.99": {s + 1: FakeRun(final=1.0, slopes=(4.0, 2.0, 1 - 0.1 * (d + 0.3)))
                           for s, d in enumerate(D)}}
    c = claims.Claims(runs, 0.1)
    c.plateau("0.99 then plateaus", "fixed-0.99")
    assert c.adjust().rows[0].verdict == "reproduced"


def test_holm_adjusts_every_p_value_of_the_experiment():
    # Holm by hand: sorted 0.01, 0.03, 0.04 times 3, 2, 1 -> 0.03, 0.06, max(0.06, 0.04);
    # NaN (no test) neither counts nor changes.
    assert claims.holm([0.01, 0.04, 0.03, math.nan])[:3] == pytest.approx([0.03, 0.06, 0.06])
    assert math.isnan(claims.holm([0.01, math.nan])[1])
    # Two claims at p = 0.032 each, their opposites near 1: four p-values. Raw (the old rule,
    # no multiplicity control): reproduced, not reproduced. Holm: 4 x 0.032 = 0.128 ->
    # inconclusive both.
    c = claims.Claims(sweep(fixed_0_85=[REFERENCE] * 10, fixed_0_99=[REFERENCE] * 10,
                            adaptive=REFERENCE + D + 0.3, frozen_control=REFERENCE - D - 0.8), 0.1)
    c.all_positive("adaptive ends above the 0.99 agent", [("adaptive", "fixed-0.99")])
    c.equivalent("frozen-control equals adaptive", "frozen-control", "fixed-0.85")
    c.stops_early("no test", "fixed-0.85")  # a count: no p-value, the same verdict both ways
    c.adjust()
    p = claims.t_sf(1.5 / SE, 9)
    assert [r.verdict for r in c.rows[:2]] == ["reproduced", "not reproduced (differs)"]
    assert [r.verdict_holm for r in c.rows[:2]] == ["inconclusive", "inconclusive"]
    assert c.rows[0].p_claim_holm == pytest.approx(4 * p)
    assert c.rows[2].verdict == c.rows[2].verdict_holm == "not reproduced"


def test_the_opposite_of_every_pair_above_0_is_bonferroni_over_the_pairs():
    # Two pairs, each below 0 at one-sided p = 0.032: some pair < 0 has p = 2 x 0.032 = 0.064.
    c = claims.Claims(sweep(fixed_0_5=[REFERENCE] * 10, fixed_0_75=REFERENCE - D - 0.3,
                            fixed_0_85=REFERENCE - D - 0.3), 0.1)
    c.all_positive("0.5 is worst", [("fixed-0.75", "fixed-0.5"), ("fixed-0.85", "fixed-0.5")])
    row = c.adjust().rows[0]
    assert row.p_opposite == pytest.approx(2 * claims.t_sf(1.5 / SE, 9))
    assert row.verdict == "inconclusive"
