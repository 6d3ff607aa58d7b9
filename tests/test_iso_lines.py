"""Iso-line labels of the component maps: on their lines, apart from each other, and never where the map is
undefined; the maps' figures label their lines with these and not with plotly.js's own labels. The battery
figure's logarithmic axis is labelled with whole numbers."""

from __future__ import annotations

import numpy as np

from dashboard.figures.iso_lines import LABEL_SPACING, _segments, iso_line_labels

X = np.linspace(-1.0, 1.0, 61)
Y = np.linspace(-1.0, 1.0, 41)


def test_segments_of_a_cone_lie_on_its_circles_and_a_saddle_splits_along_its_axes():
    cone = np.hypot(X[None, :], Y[:, None])
    segments = _segments(X, Y, cone, 0.5)
    radius = np.hypot(segments[..., 0], segments[..., 1])
    assert len(segments) > 50 and np.allclose(radius, 0.5, atol=2e-3)
    saddle = X[None, :] * Y[:, None]
    crossing = _segments(X, Y, saddle, 0.0)
    assert len(crossing) > 50 and np.abs(crossing[..., 0] * crossing[..., 1]).max() < 1e-12


def test_labels_sit_on_their_lines_apart_from_each_other_and_only_where_the_map_is_defined():
    cone = np.hypot(X[None, :], Y[:, None])
    cone[:, X < -0.3] = np.nan
    levels = (0.2, 0.25, 0.3, 0.4, 0.6, 0.8)
    labels = iso_line_labels(X, Y, cone, levels)
    assert {level for _, _, level in labels} <= set(levels) and len(labels) >= 4
    for x, y, level in labels:
        assert abs(np.hypot(x, y) - level) < 0.01 and x >= -0.3
    scaled = np.array([(x / np.ptp(X), y / np.ptp(Y)) for x, y, _ in labels])
    apart = np.linalg.norm(scaled[:, None] - scaled[None], axis=-1)[np.triu_indices(len(labels), 1)]
    assert apart.min() >= LABEL_SPACING


def test_the_component_maps_are_labelled_by_annotations_on_their_lines():
    from dashboard import component_maps as maps
    from dashboard.figures.components import BSFC_LEVELS, engine_map_figure

    engine = maps.engine_map()
    fig = engine_map_figure(engine, {}, "")
    contour = fig.data[0]
    assert contour.type == "contour" and not contour.contours.showlabels
    texts = [a.text for a in fig.layout.annotations]
    assert len(texts) >= len(BSFC_LEVELS) // 2 and set(texts) <= {f"{level:g}" for level in BSFC_LEVELS}


def test_the_battery_resistance_axis_is_labelled_in_whole_milliohms_around_its_data():
    from dashboard.figures.components import battery_figure
    from hevcore.analysis.component_maps import battery_curves

    battery = battery_curves(1.2)
    axis = battery_figure(battery, (0.4, 0.8)).layout.yaxis2
    data = np.concatenate([battery.discharge_ohm, battery.charge_ohm]) * 1000
    ticks = np.asarray(axis.tickvals)
    assert axis.type == "log" and np.all(ticks == np.round(ticks))
    assert ticks.min() <= data.min() and ticks.max() >= data.max()
    inside = ticks[(ticks >= data.min()) & (ticks <= data.max())]
    assert len(inside) >= 3 and set(inside.astype(int) // 10 ** np.floor(np.log10(inside)).astype(int)) <= {1, 2, 3, 5}
