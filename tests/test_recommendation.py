"""Decision rules, the decision curve and the bootstrap: rules agree with a direct computation from the results table
on hand-made tables, the bootstrap resamples trips within drivers, is reproducible by seed, paired between human
and automated driving, and its intervals contain the point estimates."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hevcore.analysis import load_results, saving_by_motor
from hevcore.analysis.bootstrap import resample_counts
from hevcore.analysis.decision_rules import (
    DEFAULT_RULE,
    THRESHOLDS,
    AbsoluteMargin,
    NetPresentValue,
    RelativeShare,
    parse_rule,
)
from hevcore.analysis.economics import Economics
from hevcore.analysis.recommendation import decision_curve, recommend, recommendations_by_driver, recommended_motor
from hevcore.analysis.trip_savings import result_columns, trip_savings
from hevcore.errors import RecommendationError

MOTORS = (5.0, 8.0, 12.0, 20.0, 30.0, 40.0)
ECONOMICS = Economics(motor_usd_per_kw=13.7, motor_fixed_usd=190.0, inverter_usd_per_kw=7.0, inverter_fixed_usd=165.0,
                      battery_usd_per_kwh=345.0, battery_kwh=1.2, integration_usd=500.0, km_per_year=18_667.0,
                      fuel_usd_per_l=0.87, discount_rate=0.03, years=15)


@pytest.fixture(scope="module")
def shipped():
    return load_results()


@pytest.fixture(scope="module")
def shipped_savings(shipped):
    return trip_savings(shipped)


@pytest.fixture(scope="module")
def shipped_counts(shipped_savings):
    return resample_counts(shipped_savings.drivers, 2000, seed=7)


def random_table(make_results, seed: int, trips: int = 40):
    """Savings that rise with motor size, with noise, for trips of four drivers; human and automated."""
    rng = np.random.default_rng(seed)
    drivers = [f"D{1 + i % 4}" for i in range(trips)]
    base = np.array([30.0, 35.0, 42.0, 45.0, 46.5, 47.5])
    saving = {d: base + shift + rng.normal(0.0, 3.0, (trips, len(MOTORS))) for d, shift in (("hd", 0.0), ("av", 2.0))}
    icev = {d: rng.uniform(6.0, 11.0, trips) for d in saving}
    distance = {d: rng.uniform(2.0, 25.0, trips) for d in saving}
    return make_results(saving, MOTORS, drivers, icev, distance)


def direct_threshold_choice(table: pd.DataFrame, driving: str, kind: str, threshold: float,
                            driver: str | None = None) -> float:
    """The rule computed straight from the rows: group means, then the smallest motor that qualifies."""
    rows = table[(table["driving"] == driving) & (table["powertrain"] == "hev")]
    if driver is not None:
        rows = rows[rows["driver"] == driver]
    means = rows.groupby("motor_kw")["dfc_h_pct"].mean().sort_index()
    largest = means.iloc[-1]
    bar = largest - threshold if kind == "abs" else threshold / 100.0 * largest
    return float(means[means >= bar].index.min())


def direct_npv_choice(table: pd.DataFrame, driving: str, economics: Economics) -> float:
    """NPV straight from the rows: litres saved over all trips per km driven, a year of it, discounted."""
    rows = table[table["driving"] == driving]
    icev = rows[rows["powertrain"] == "icev"].set_index("cycle")
    best, best_npv = None, -np.inf
    for kw, hev in rows[rows["powertrain"] == "hev"].groupby("motor_kw"):
        hev = hev.set_index("cycle")
        litres_saved = ((icev["fc_l_per_100km"] - hev["fc_l_per_100km"]) * icev["distance_km"] / 100.0).sum()
        per_km = litres_saved / icev["distance_km"].sum()
        yearly = per_km * economics.km_per_year * economics.fuel_usd_per_l
        present = sum(yearly / (1.0 + economics.discount_rate) ** t for t in range(1, economics.years + 1))
        cost = (economics.motor_fixed_usd + economics.inverter_fixed_usd + economics.integration_usd
                + (economics.motor_usd_per_kw + economics.inverter_usd_per_kw) * kw
                + economics.battery_usd_per_kwh * economics.battery_kwh)
        if present - cost > best_npv:
            best, best_npv = float(kw), present - cost
    return best


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_threshold_rules_agree_with_a_direct_computation(make_results, seed):
    table = random_table(make_results, seed)
    savings = trip_savings(table)
    for kind in ("abs", "rel"):
        curve = decision_curve(savings, kind)
        for row in curve.itertuples():
            assert row.motor_kw == direct_threshold_choice(table, row.driving, kind, row.threshold), row
    for driver in ("D1", "D3"):
        for name, kind, threshold in (("abs:2", "abs", 2.0), ("rel:96", "rel", 96.0)):
            answer = recommend(savings, parse_rule(name), driver=driver)
            for driving in ("hd", "av"):
                assert answer.drivings[driving].motor_kw == direct_threshold_choice(table, driving, kind, threshold,
                                                                                   driver)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_npv_rule_agrees_with_a_direct_computation(make_results, seed):
    table = random_table(make_results, seed)
    savings = trip_savings(table)
    for price in (0.2, 0.87, 2.5):
        economics = ECONOMICS.with_changes(fuel_usd_per_l=price)
        answer = recommend(savings, NetPresentValue(economics))
        for driving in ("hd", "av"):
            assert answer.drivings[driving].motor_kw == direct_npv_choice(table, driving, economics)


def test_rules_on_a_small_table_worked_by_hand(make_results):
    # Two trips of one driver; mean savings 30, 44 and 45 % for 5, 12 and 40 kW.
    table = make_results({"hd": [[28.0, 43.0, 44.0], [32.0, 45.0, 46.0]]}, (5.0, 12.0, 40.0), ["D1", "D1"])
    choice = {name: recommended_motor(table, parse_rule(name))["hd"]
              for name in ("abs:0.5", "abs:1", "abs:1.5", "abs:15", "rel:95", "rel:97.7", "rel:97.8", "rel:60")}
    assert choice == {"abs:0.5": 40.0, "abs:1": 12.0, "abs:1.5": 12.0, "abs:15": 5.0, "rel:95": 12.0,
                      "rel:97.7": 12.0, "rel:97.8": 40.0, "rel:60": 5.0}


def test_the_largest_motor_is_chosen_when_no_smaller_one_qualifies(make_results):
    # Every motor loses fuel: rel:P still names a motor, the largest (the reference).
    table = make_results({"hd": [[-5.0, -3.0, -1.0]]}, (5.0, 12.0, 40.0), ["D1"])
    assert recommended_motor(table, RelativeShare(90.0))["hd"] == 40.0
    assert recommended_motor(table, AbsoluteMargin(0.0))["hd"] == 40.0


@pytest.mark.parametrize("text, name", [("abs:1.5", "abs:1.5"), (" REL:95 ", "rel:95"), ("abs:0", "abs:0"),
                                        ("npv", "npv"), ("rel:100", "rel:100")])
def test_rule_names_round_trip(text, name):
    assert parse_rule(text, ECONOMICS).name == name
    assert parse_rule(parse_rule(text, ECONOMICS).name, ECONOMICS) == parse_rule(text, ECONOMICS)


@pytest.mark.parametrize("text, message", [("foo", "unknown rule"), ("abs", "unknown rule"), ("abs:x", "a number"),
                                           ("abs:-1", "between 0 and 100"), ("rel:0", "above 0"),
                                           ("rel:120", "at most 100"), ("npv:3", "unknown rule"),
                                           ("rel:nan", "above 0")])
def test_bad_rules_are_refused_with_a_message(text, message):
    with pytest.raises(RecommendationError, match=message):
        parse_rule(text, ECONOMICS)


def test_the_default_rule_is_todays_reading_of_the_study(shipped):
    assert DEFAULT_RULE == AbsoluteMargin(1.5)
    means = saving_by_motor(shipped)
    for driving, kw in recommended_motor(shipped).items():
        group = means[means["driving"] == driving].set_index("motor_kw")["mean"]
        assert group[kw] >= group.iloc[-1] - 1.5
        assert all(group[smaller] < group.iloc[-1] - 1.5 for smaller in group.index if smaller < kw)


def test_decision_curves_are_monotone_and_meet_the_rules(shipped_savings):
    for kind, sign in (("abs", -1), ("rel", 1)):
        curve = decision_curve(shipped_savings, kind)
        assert set(curve["threshold"]) == set(THRESHOLDS[kind])
        for _, one in curve.groupby("driving"):
            steps = np.diff(one.sort_values("threshold")["motor_kw"].to_numpy())
            # A looser abs margin never asks for a larger motor; a higher rel share never for a smaller one.
            assert (sign * steps >= 0).all()
    point = decision_curve(shipped_savings, "abs", thresholds=[1.5]).set_index("driving")["motor_kw"]
    answer = recommend(shipped_savings, AbsoluteMargin(1.5))
    assert point.to_dict() == {driving: found.motor_kw for driving, found in answer.drivings.items()}


def test_means_are_the_studys_means(shipped, shipped_savings):
    means = saving_by_motor(shipped).set_index(["driving", "motor_kw"])["mean"]
    answer = recommend(shipped_savings)
    for driving, found in answer.drivings.items():
        for row in found.by_motor.itertuples():
            assert row.mean_saving_pct == pytest.approx(means[driving, row.motor_kw], abs=1e-12)


def test_incomplete_trips_are_left_out_of_every_motor_and_driving(make_results):
    table = make_results({"hd": [[30.0, 40.0], [20.0, 30.0], [10.0, 60.0]], "av": [[31.0, 41.0], [21.0, 31.0],
                                                                                   [11.0, 61.0]]},
                         (5.0, 40.0), ["D1", "D1", "D2"])
    failed = (table["cycle"] == "trip-002") & (table["driving"] == "av") & (table["motor_kw"] == 40.0)
    table.loc[failed, "status"] = "infeasible"
    savings = trip_savings(table)
    assert list(savings.cycles) == ["trip-000", "trip-001"]
    assert savings.means("hd", savings.cohort()).saving_pct.tolist() == [25.0, 35.0]


def test_a_subset_of_rows_pairs_as_the_table_of_those_rows(make_results):
    # Paired by index from the whole table's columns, as a sensitivity sweep's variants are, or from the rows alone.
    table = make_results({"hd": [[30.0, 40.0], [20.0, 30.0], [10.0, 60.0]], "av": [[31.0, 41.0], [21.0, 31.0],
                                                                                   [11.0, 61.0]]},
                         (5.0, 40.0), ["D1", "D2", "D2"])
    table.loc[(table["cycle"] == "trip-001") & (table["motor_kw"] == 5.0), "status"] = "infeasible"
    rows = np.flatnonzero((table["cycle"] != "trip-000").to_numpy())
    paired, alone = result_columns(table).savings(rows), trip_savings(table.iloc[rows])
    assert list(paired.cycles) == list(alone.cycles) == ["trip-002"] and list(paired.drivers) == ["D2"]
    for driving in ("hd", "av"):
        assert paired.saving_pct[driving].tolist() == alone.saving_pct[driving].tolist()
        assert paired.fuel_saved_l_per_100km[driving].tolist() == alone.fuel_saved_l_per_100km[driving].tolist()
        assert paired.distance_km[driving].tolist() == alone.distance_km[driving].tolist()


@pytest.mark.parametrize("which", ["interleaved", "shipped"])
def test_cohort_means_over_resamples_are_the_weighted_means_of_each_cohorts_trips(make_results, shipped_savings,
                                                                                  which):
    # The random table's drivers alternate trip by trip; the shipped table's trips come in blocks by driver.
    savings = trip_savings(random_table(make_results, 3)) if which == "interleaved" else shipped_savings
    counts = resample_counts(savings.drivers, 50, seed=1)
    names, means = savings.cohort_means("av", counts)
    for c, name in enumerate(names):
        trips = savings.cohort(name)
        w = counts[:, trips].astype(float)
        expected = w @ savings.saving_pct["av"][trips] / w.sum(axis=1, keepdims=True)
        distance = savings.distance_km["av"][trips]
        fuel = (w * distance) @ savings.fuel_saved_l_per_100km["av"][trips] / (w @ distance)[:, None]
        np.testing.assert_allclose(means.saving_pct[:, c], expected, rtol=1e-12)
        np.testing.assert_allclose(means.fuel_saved_l_per_100km[:, c], fuel, rtol=1e-12)


def test_means_over_read_only_resamples_are_kept_and_over_writable_weights_recomputed(shipped_savings):
    counts = resample_counts(shipped_savings.drivers, 20, seed=3)
    with pytest.raises(ValueError):
        counts[0, 0] = 5
    assert shipped_savings.means("hd", None, counts) is shipped_savings.means("hd", None, counts)
    weights = np.array(counts)
    before = shipped_savings.means("hd", None, weights).saving_pct.copy()
    weights[:] = 1
    after = shipped_savings.means("hd", None, weights).saving_pct
    assert not np.allclose(before, after)
    np.testing.assert_allclose(after, np.broadcast_to(shipped_savings.saving_pct["hd"].mean(axis=0), after.shape),
                               rtol=1e-12)


def test_unknown_driver_and_unusable_tables_give_messages(make_results, shipped_savings):
    with pytest.raises(RecommendationError, match="no trips of driver 'D99'.*D1, D2"):
        recommend(shipped_savings, driver="D99")
    with pytest.raises(RecommendationError, match="lacks the columns"):
        trip_savings(pd.DataFrame({"cycle": ["a"]}))
    icev_only = make_results({"hd": np.zeros((2, 0))}, (), ["D1", "D2"])
    with pytest.raises(RecommendationError, match="hybrids and the baseline car"):
        trip_savings(icev_only)


# --- the bootstrap -------------------------------------------------------------------------------------------------

def test_resamples_keep_each_drivers_trip_count_and_follow_the_seed():
    drivers = np.array(["D1"] * 5 + ["D2"] * 3 + ["D3"] * 1 + ["D1"] * 2, dtype=object)
    counts = resample_counts(drivers, 500, seed=3)
    assert counts.shape == (500, drivers.size) and counts.dtype == np.int32
    for driver in ("D1", "D2", "D3"):
        assert (counts[:, drivers == driver].sum(axis=1) == (drivers == driver).sum()).all()
    assert (counts[:, drivers == "D3"] == 1).all()  # a driver of one trip always draws that trip
    np.testing.assert_array_equal(counts, resample_counts(drivers, 500, seed=3))
    assert not np.array_equal(counts, resample_counts(drivers, 500, seed=4))
    # Each of D1's seven trips is drawn about once per resample on average.
    np.testing.assert_allclose(counts[:, drivers == "D1"].mean(axis=0), 1.0, atol=0.15)
    with pytest.raises(RecommendationError):
        resample_counts(drivers, 0)


def test_intervals_contain_the_point_estimates_and_probabilities_add_up(shipped_savings, shipped_counts):
    for name in ("abs:1.5", "rel:95"):
        answer = recommend(shipped_savings, parse_rule(name), counts=shipped_counts)
        assert answer.resamples == 2000
        for found in answer.drivings.values():
            table = found.by_motor
            assert ((table["ci95_low"] < table["mean_saving_pct"])
                    & (table["mean_saving_pct"] < table["ci95_high"])).all()
            assert table["probability"].sum() == pytest.approx(1.0)
            assert found.probability == table.set_index("motor_kw").loc[found.motor_kw, "probability"]
            assert found.probability >= 0.5
            assert found.gain_pp.ci95_low < found.gain_pp.mean < found.gain_pp.ci95_high
        gap = answer.gain_difference_pp
        assert gap.ci95_low < gap.mean < gap.ci95_high


def test_the_bootstrap_is_reproducible_by_seed(shipped_savings):
    def answer(seed):
        return recommend(shipped_savings, parse_rule("rel:95"), counts=resample_counts(shipped_savings.drivers, 2000,
                                                                                       seed)).to_json()
    assert answer(11) == answer(11)
    assert answer(11) != answer(12)


def test_human_and_automated_share_the_resamples(make_results):
    # The automated twin saves exactly 3 points more than its human trip with every motor: paired, the gains
    # differ by exactly 0 in every resample; the intervals of each driving alone are wide.
    rng = np.random.default_rng(5)
    human = 30.0 + np.cumsum(rng.uniform(0.0, 5.0, (30, len(MOTORS))), axis=1)
    table = make_results({"hd": human, "av": human + 3.0}, MOTORS, [f"D{i % 3}" for i in range(30)])
    savings = trip_savings(table)
    answer = recommend(savings, counts=resample_counts(savings.drivers, 2000, seed=1))
    gap = answer.gain_difference_pp
    assert gap.mean == pytest.approx(0.0, abs=1e-9)
    assert gap.ci95_low == pytest.approx(0.0, abs=1e-9) and gap.ci95_high == pytest.approx(0.0, abs=1e-9)
    human_gain = answer.drivings["hd"].gain_pp
    assert human_gain.ci95_high - human_gain.ci95_low > 1.0
    np.testing.assert_allclose(answer.drivings["av"].by_motor["ci95_low"],
                               answer.drivings["hd"].by_motor["ci95_low"] + 3.0)


def test_per_driver_table_matches_each_cohorts_answer(shipped_savings, shipped_counts):
    rules = [parse_rule("abs:1.5"), parse_rule("rel:95"), NetPresentValue(ECONOMICS)]
    table = recommendations_by_driver(shipped_savings, rules, shipped_counts)
    assert set(table["driver"]) == {"all", *shipped_savings.driver_names}
    assert len(table) == (1 + len(shipped_savings.driver_names)) * 2 * len(rules)
    for driver in ("all", "D1", "D4", "D20"):
        for rule in rules:
            answer = recommend(shipped_savings, rule, driver=driver, counts=shipped_counts)
            rows = table[(table["driver"] == driver) & (table["rule"] == rule.name)].set_index("driving")
            for driving, found in answer.drivings.items():
                assert rows.loc[driving, "motor_kw"] == found.motor_kw
                assert rows.loc[driving, "probability"] == pytest.approx(found.probability)
                assert rows.loc[driving, "trips"] == answer.trips
    # A driver with one trip: every resample is that trip, so the answer is certain and the interval a point.
    single = recommend(shipped_savings, driver="D20", counts=shipped_counts)
    assert single.trips == 1 and single.drivings["hd"].probability == 1.0
    by_motor = single.drivings["hd"].by_motor
    np.testing.assert_allclose(by_motor["ci95_low"], by_motor["mean_saving_pct"])


def test_without_a_bootstrap_there_are_no_intervals(shipped_savings):
    answer = recommend(shipped_savings, parse_rule("npv", ECONOMICS))
    found = answer.to_json()
    assert found["resamples"] == 0 and found["hd"]["probability"] is None
    assert all(row["ci95_low"] is None and row["npv_usd"] is not None for row in found["hd"]["by_motor"])
    assert found["hd"]["fuel_price_switch"]["motor_kw"] == found["hd"]["motor_kw"]
