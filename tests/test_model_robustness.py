"""Robustness to the model's estimates on a hand-made sensitivity table: the tornado's changes are the variants'
mean savings minus the base's, parameters are ranked by their swing, and the table of changed recommendations names
exactly the variants that move the answer."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hevcore.analysis.decision_rules import AbsoluteMargin, NetPresentValue, RelativeShare
from hevcore.analysis.economics import load_economics
from hevcore.analysis.model_robustness import (PAIR_COLUMNS, load_sensitivity, recommendation_changes, tornado,
                                               variant_pairs)
from hevcore.errors import RecommendationError
from tests.hand_tables import SHIFTS, VARIANTS, sensitivity_tables, write_sweep_folder


@pytest.fixture(scope="module")
def sensitivity():
    return sensitivity_tables()


def test_tornado_changes_are_the_variants_means_minus_the_base(sensitivity):
    rows, variants = sensitivity
    table = tornado(variant_pairs(rows, variants))
    assert set(table["variant"]) == set(SHIFTS) - {"base"}
    for row in table.itertuples():
        picked = rows[(rows["variant"] == row.variant) & (rows["driving"] == row.driving)
                      & (rows["motor_kw"] == 12.0)]
        base = rows[(rows["variant"] == "base") & (rows["driving"] == row.driving) & (rows["motor_kw"] == 12.0)]
        assert row.mean_saving_pct == pytest.approx(picked["dfc_h_pct"].mean())
        assert row.base_pct == pytest.approx(base["dfc_h_pct"].mean())
        assert row.change_pp == pytest.approx(SHIFTS[row.variant].get(row.driving, [0.0] * 3)[1])
    # Ranked by the largest change in either driving: fuel cut-off (4 points), iron losses (2), battery (0.5).
    ranks = table.drop_duplicates("parameter").set_index("parameter")["rank"]
    assert list(ranks.sort_values().index) == ["engine.fuel_cut_off", "motor.loss_shares.iron", "battery.energy_kwh"]
    iron = table[table["parameter"] == "motor.loss_shares.iron"]
    assert set(iron["level"]) == {"low", "high"} and len(iron) == 4


def test_tornado_at_another_motor(sensitivity):
    rows, variants = sensitivity
    table = tornado(variant_pairs(rows, variants), motor_kw=40.0).set_index(["variant", "driving"])
    assert table.loc[("iron-low", "hd"), "change_pp"] == pytest.approx(1.0)
    assert table.loc[("fuel-cut", "av"), "change_pp"] == pytest.approx(0.0)
    with pytest.raises(RecommendationError, match="no 20 kW motor"):
        tornado(variant_pairs(rows, variants), motor_kw=20.0)


def test_changed_recommendations_are_exactly_the_variants_that_move_the_answer(sensitivity):
    rows, variants = sensitivity
    rules = [AbsoluteMargin(1.5), RelativeShare(95.0), NetPresentValue(load_economics())]
    table = recommendation_changes(variant_pairs(rows, variants), rules)
    assert len(table) == 4 * 2 * len(rules)
    changed = table[table["changed"] & (table["rule"] == "abs:1.5")]
    assert sorted(zip(changed["variant"], changed["driving"], changed["motor_kw"])) == [
        ("fuel-cut", "av", 40.0), ("iron-high", "hd", 40.0)]
    assert (table.loc[table["rule"] == "abs:1.5", "base_motor_kw"] == 12.0).all()
    # rel:95 asks 95 % of 45 = 42.75 (human) and of 49 = 46.55 (automated): 42 and 44 miss it too.
    rel = table[table["changed"] & (table["rule"] == "rel:95")]
    assert set(zip(rel["variant"], rel["driving"])) == {("fuel-cut", "av"), ("iron-high", "hd")}
    # The battery's cost is the same for every motor, so a smaller pack alone does not move the NPV answer.
    npv = table[(table["rule"] == "npv") & (table["variant"] == "small-pack")]
    assert not npv["changed"].any()
    assert set(table["description"]) == set(VARIANTS["description"])


def test_a_sweeps_results_folder_reads_back_and_missing_ones_give_a_hint(sensitivity, tmp_path):
    rows, variants = sensitivity
    folder = tmp_path / "sensitivity"
    write_sweep_folder(folder, rows, variants)
    read_rows, read_variants = load_sensitivity(folder)
    assert len(read_rows) == len(rows) and set(read_rows["variant"]) == set(SHIFTS)
    assert list(read_variants["description"]) == ["the shipped parameters", *variants["description"]]
    compared = ["variant", "parameter", "level", "driving", "mean_saving_pct", "change_pp", "rank"]
    pd.testing.assert_frame_equal(tornado(variant_pairs(read_rows, read_variants))[compared],
                                  tornado(variant_pairs(rows, variants))[compared], check_dtype=False)
    with pytest.raises(RecommendationError, match="no sensitivity results.*hevcore sweep"):
        load_sensitivity(tmp_path / "nowhere")
    (folder / "_variants.csv").unlink()
    with pytest.raises(RecommendationError, match="variants table"):
        load_sensitivity(folder)


def test_reading_only_the_paired_columns_gives_the_same_tornado_and_changes(sensitivity, tmp_path):
    rows, variants = sensitivity
    folder = tmp_path / "sensitivity"
    write_sweep_folder(folder, rows.drop(columns="controller", errors="ignore"), variants)
    full_rows, full_variants = load_sensitivity(folder)
    # A column the sweep did not write (here the controller) is left out, not an error.
    few_rows, few_variants = load_sensitivity(folder, PAIR_COLUMNS)
    assert list(few_rows.columns) == [c for c in PAIR_COLUMNS if c in full_rows.columns]
    assert "controller" not in few_rows.columns and len(few_rows) == len(full_rows)
    assert isinstance(few_rows["variant"].dtype, pd.CategoricalDtype)
    pd.testing.assert_frame_equal(tornado(variant_pairs(few_rows, few_variants)),
                                  tornado(variant_pairs(full_rows, full_variants)))
    rules = [AbsoluteMargin(1.5), RelativeShare(95.0), NetPresentValue(load_economics())]
    pd.testing.assert_frame_equal(recommendation_changes(variant_pairs(few_rows, few_variants), rules),
                                  recommendation_changes(variant_pairs(full_rows, full_variants), rules))


def test_variants_are_compared_with_the_base_on_the_trips_both_solved(sensitivity):
    # The fuel cut-off variant loses its first trip (it could not be solved): the base is compared without it too.
    rows, variants = sensitivity
    lost = (rows["variant"] == "fuel-cut") & (rows["cycle"] == "trip-000") & (rows["motor_kw"] == 40.0)
    pairs = {p.info["variant"]: p for p in variant_pairs(rows.assign(status=rows["status"].where(~lost, "infeasible")),
                                                         variants)}
    assert list(pairs["fuel-cut"].base.cycles) == list(pairs["fuel-cut"].variant.cycles)
    assert "trip-000" not in set(pairs["fuel-cut"].base.cycles) and "trip-000" in set(pairs["iron-low"].base.cycles)
    table = tornado(list(pairs.values())).set_index(["variant", "driving"])
    base = rows[(rows["variant"] == "base") & (rows["cycle"] != "trip-000") & (rows["motor_kw"] == 12.0)]
    assert table.loc[("fuel-cut", "av"), "base_pct"] == pytest.approx(
        base.loc[base["driving"] == "av", "dfc_h_pct"].mean())


def test_a_variant_without_a_parameter_is_named_by_itself(sensitivity):
    rows, variants = sensitivity
    unnamed = variants.assign(parameter=variants["parameter"].where(variants["variant"] != "fuel-cut", ""))
    table = tornado(variant_pairs(rows, unnamed))
    assert "fuel-cut" in set(table["parameter"])


def test_tables_that_cannot_be_read_give_messages(sensitivity):
    rows, variants = sensitivity
    with pytest.raises(RecommendationError, match="unperturbed 'base'"):
        tornado(variant_pairs(rows[rows["variant"] != "base"], variants))
    with pytest.raises(RecommendationError, match="not in the variants table"):
        variant_pairs(rows, variants[variants["variant"] != "fuel-cut"])
    with pytest.raises(RecommendationError, match="lacks the columns description"):
        variant_pairs(rows, variants.drop(columns="description"))
    bigger = rows[(rows["variant"] == "base") & (rows["powertrain"] == "hev")].assign(battery_kwh=2.4)
    grid = pd.concat([rows, bigger], ignore_index=True)
    with pytest.raises(RecommendationError, match="several values of battery_kwh"):
        tornado(variant_pairs(grid, variants))


def test_a_battery_grid_is_read_at_the_bases_battery(sensitivity):
    # A second battery size for every variant, saving 10 points more: read at 1.2 kWh the answer is as before; the
    # baseline cars (no battery) serve both sizes.
    rows, variants = sensitivity
    hybrids = rows[(rows["powertrain"] == "hev") & (rows["battery_kwh"] == 1.2) & (rows["variant"] != "base")]
    bigger = hybrids.assign(battery_kwh=2.4, dfc_h_pct=hybrids["dfc_h_pct"] + 10.0)
    grid = pd.concat([rows, bigger], ignore_index=True)
    pd.testing.assert_frame_equal(tornado(variant_pairs(grid, variants)), tornado(variant_pairs(rows, variants)))
    table = recommendation_changes(variant_pairs(grid, variants), [NetPresentValue(load_economics())])
    assert set(table["base_motor_kw"]) <= {5.0, 12.0, 40.0}


def test_a_controller_grid_is_read_at_the_bases_controller(sensitivity):
    # The variants' hybrids also under A-ECMS, saving 5 points less: read at the base's optimum the answer is as
    # before, read at A-ECMS every variant's hybrids come from those rows (the base has only the optimum's).
    rows, variants = sensitivity
    hybrids = rows[(rows["powertrain"] == "hev") & (rows["variant"] != "base")]
    grid = pd.concat([rows, hybrids.assign(controller="aecms", dfc_h_pct=hybrids["dfc_h_pct"] - 5.0)],
                     ignore_index=True)
    pd.testing.assert_frame_equal(tornado(variant_pairs(grid, variants)), tornado(variant_pairs(rows, variants)))
    moved = tornado(variant_pairs(grid, variants, controller="aecms")).set_index(["variant", "driving"])
    before = tornado(variant_pairs(rows, variants)).set_index(["variant", "driving"])
    assert np.allclose(moved["mean_saving_pct"], before["mean_saving_pct"] - 5.0)
    assert np.allclose(moved["base_pct"], before["base_pct"])


def test_a_variant_without_hybrids_at_the_bases_battery_is_named(sensitivity):
    # The fuel cut-off variant's hybrids at two other batteries: none at the base's 1.2 kWh to read.
    rows, variants = sensitivity
    theirs = (rows["variant"] == "fuel-cut") & (rows["powertrain"] == "hev")
    moved = rows.assign(battery_kwh=rows["battery_kwh"].mask(theirs, np.where(rows["motor_kw"] > 10.0, 2.4, 3.6)))
    with pytest.raises(RecommendationError, match="variant 'fuel-cut' has no hybrids at the base's battery"):
        variant_pairs(moved, variants)
