"""Where the How it works page puts the Sankey diagrams' nodes: columns by the longest path, nodes stacked as
d3-sankey stacks them and kept apart, and columns spaced so that no label runs into another label or into a node."""

from __future__ import annotations

import pytest

from dashboard import teaching_figures as tf
from dashboard.figures import sankey_layout as sl
from hevcore.analysis.energy_flows import energy_flows

SCREEN_1024_PX = 850.0
"""Width of the diagrams on a 1024 px wide screen."""


def test_columns_follow_the_longest_path_and_every_end_is_in_the_last():
    links = {("a", "b"): 2.0, ("b", "c"): 1.0, ("a", "d"): 1.0, ("b", "e"): 1.0, ("c", "f"): 1.0}
    assert sl.columns(list("abcdef"), links) == {"a": 0, "b": 1, "c": 2, "d": 3, "e": 3, "f": 3}
    with pytest.raises(ValueError, match="loop"):
        sl.columns(["a", "b"], {("a", "b"): 1.0, ("b", "a"): 1.0})


def _diagram(flows, height_px: float):
    """Nodes, links, labels and the layout of one diagram as the page draws it."""
    links = tf.shown_flows(flows)
    trace = tf.sankey_trace(flows, {"x": [0, 1], "y": [0, 1]}, height_px)
    names = tf.sankey_nodes(links)
    column = sl.columns(names, links)
    line = {name: sl.LINE_EM * tf.FONT_PX for name, label in zip(names, trace.node.label) if label}
    _, height = sl.vertical_positions(names, links, column, height_px, tf.NODE_PAD_PX, line)
    # Where the nodes are drawn: their centres as handed to plotly.js.
    top = {name: share * height_px - height[name] / 2 for name, share in zip(names, trace.node.y)}
    return names, links, list(trace.node.label), list(trace.node.x), list(trace.node.y), column, top, height


def _overlaps(names, labels, x, column, top, height, width_px: float) -> list[str]:
    """Labels that run into another label or into a node of another column, the diagram ``width_px`` wide."""
    last = max(column.values())
    half = tf.NODE_PX / 2
    boxes = {}
    for name, label, share in zip(names, labels, x):
        centre = share * width_px
        boxes[name, "node"] = (centre - half, centre + half, top[name], top[name] + height[name])
        if label:
            wide = sl.label_px(label, tf.FONT_PX)
            left = centre - half - wide if column[name] == last else centre + half
            middle, line = top[name] + height[name] / 2, sl.LINE_EM * tf.FONT_PX / 2
            boxes[name, "label"] = (left, left + wide, middle - line, middle + line)
    found = []
    for (a, kind_a), (x0, x1, y0, y1) in boxes.items():
        for (b, kind_b), (u0, u1, v0, v1) in boxes.items():
            # A pixel of slack: a line is 1.25 em, more than its letters.
            if kind_a == "label" and column[a] != column[b] and x0 < u1 - 1 and u0 < x1 - 1 and y0 < v1 - 1 \
                    and v0 < y1 - 1:
                found.append(f"{a}'s label runs into {b}'s {kind_b}")
    return found


@pytest.mark.parametrize("motor_kw", [12, 40])
def test_the_labels_keep_clear_of_each_other_and_of_the_nodes(optimum, motor_kw):
    icev, hybrid = energy_flows(optimum("urban", 0)), energy_flows(optimum("urban", motor_kw))
    for flows, width_px in ((icev, sl.DESIGN_WIDTH_PX), (hybrid, SCREEN_1024_PX)):
        names, links, labels, x, y, column, top, height = _diagram(flows, 446.0 if flows is icev else 357.0)
        assert _overlaps(names, labels, x, column, top, height, width_px) == []
        # plotly.js leaves a node where it would put it if a coordinate is 0: none is.
        assert all(0 < share < 1 for share in x + y)
        by_column = sorted(set(zip((column[n] for n in names), x)))
        assert [c for c, _ in by_column] == sorted(set(column.values())), "one position per column"
        assert [share for _, share in by_column] == sorted(share for _, share in by_column)
        assert by_column[0][1] == pytest.approx(tf.NODE_PX / 2 / sl.DESIGN_WIDTH_PX)
        assert by_column[-1][1] == pytest.approx(1 - tf.NODE_PX / 2 / sl.DESIGN_WIDTH_PX)
    # Without the layout, plotly.js spaces the columns evenly: the ICEV's labels then overlap at the design width.
    names, links, labels, x, y, column, top, height = _diagram(icev, 446.0)
    last = max(column.values())
    even = [(tf.NODE_PX / 2 + column[n] * (sl.DESIGN_WIDTH_PX - tf.NODE_PX) / last) / sl.DESIGN_WIDTH_PX
            for n in names]
    assert _overlaps(names, labels, even, column, top, height, sl.DESIGN_WIDTH_PX)


@pytest.mark.parametrize("height_px", [300.0, 440.0])
def test_the_nodes_of_a_column_keep_apart_within_the_diagram(optimum, height_px):
    flows = energy_flows(optimum("urban", 12))
    names, links, labels, x, y, column, top, height = _diagram(flows, height_px)
    size = sl.node_sizes(names, links)
    scale = {height[n] / size[n] for n in names}
    assert max(scale) == pytest.approx(min(scale)), "heights in proportion to the flows"
    line = sl.LINE_EM * tf.FONT_PX
    labelled = {name for name, label in zip(names, labels) if label}
    for c in set(column.values()):
        stack = sorted((n for n in names if column[n] == c), key=top.get)
        assert top[stack[0]] >= -1e-9 and top[stack[-1]] + height[stack[-1]] <= height_px + 1e-9
        lines_fit = sum(height[n] for n in stack) + sum(
            max(tf.NODE_PAD_PX, line - (height[a] + height[b]) / 2) if {a, b} <= labelled else tf.NODE_PAD_PX
            for a, b in zip(stack, stack[1:])) <= height_px
        for above, below in zip(stack, stack[1:]):
            assert top[below] - top[above] - height[above] >= tf.NODE_PAD_PX - 1e-9
            if lines_fit and {above, below} <= labelled:
                middles = top[below] + height[below] / 2 - top[above] - height[above] / 2
                assert middles >= line - 1e-9, f"{above} and {below} share a line"
    # d3-sankey's stacking, nodes moved off the last column's lines by at most MOVE_LINES lines (or pushed by one).
    relaxed, _ = sl.vertical_positions(names, links, column, height_px, tf.NODE_PAD_PX,
                                       dict.fromkeys(labelled, line))
    moved = [name for name in names if abs(top[name] - relaxed[name]) > 1e-6]
    assert len(moved) <= 4
    assert all(abs(top[name] - relaxed[name]) <= 2 * sl.MOVE_LINES * line for name in moved)


def test_the_figure_hands_plotly_a_position_for_every_node(optimum):
    icev, hybrid = energy_flows(optimum("urban", 0)), energy_flows(optimum("urban", 12))
    fig = tf.energy_sankey_figure(icev, hybrid, "HEV 12 kW")
    for trace in fig.data:
        assert len(trace.node.x) == len(trace.node.y) == len(trace.node.label) > 5
        assert all(trace.node.x) and all(trace.node.y)
