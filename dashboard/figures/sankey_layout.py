"""Where to put the nodes of a Sankey diagram so that their labels do not run into each other.

plotly.js spaces a diagram's columns evenly and writes each node's label to the right of it, except in the last
column, where the label goes to the left. On the How it works page the last column holds the losses, with long
names, and the column before it the kinetic energy or the generator: their labels met at every width up to about
1300 px. Here the columns are spaced by what their labels need (the gap before the last column holds a label from
each side where two would share a line), and the nodes are stacked in each column near the middle of what they
connect to, as plotly.js would, then a node whose label would reach the nodes or labels of a column further right
moved, a little, off their lines; the positions are handed to plotly.js (``node.x``, ``node.y``).

Pure functions: names, flows and sizes in, positions out.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Mapping, Sequence

CHARACTER_EM = 0.47
"""Average width of a label's character, in ems of its font (the dashboard's sans-serif)."""
LABEL_GAP_PX = 10.0
"""Room beside a label: from the node to its text, and before the next column."""
RELAXATIONS, RELAXATION_DECAY = 32, 0.99
"""d3-sankey's: times the nodes are moved towards the middle of their neighbours, and the share of the way they
move, 0.99 the first time, 0.99 times less each time after."""
EDGE = 1e-3
"""Nearest a vertical position comes to 0 or 1: plotly.js leaves a node where it would put it if either coordinate
is 0."""
LINE_EM = 1.25
"""Height of a line of label, in ems."""
MOVE_LINES = 2.0
"""Farthest a node is moved to keep its label off the nodes and labels further right, in lines."""
DESIGN_WIDTH_PX = 740.0
"""Width the columns are spaced for: the diagrams' on an 800 px wide screen. Wider, the diagram spreads out, and
whatever kept clear at this width keeps clear."""


def label_px(label: str, font_px: float) -> float:
    """Estimated width of a one-line label, px."""
    return len(label) * CHARACTER_EM * font_px


def columns(nodes: Sequence[str], links: Mapping[tuple[str, str], float]) -> dict[str, int]:
    """Column of every node: its longest path from a node without inflow, every node without outflow in the last
    column (as plotly.js arranges them). The links must not form a loop."""
    depth = dict.fromkeys(nodes, 0)
    changed = True
    for _ in range(len(nodes)):
        if not changed:
            break
        changed = False
        for source, target in links:
            if depth[target] < depth[source] + 1:
                depth[target], changed = depth[source] + 1, True
    if changed:
        raise ValueError("the flows form a loop")
    last = max(depth.values(), default=0)
    sources = {source for source, _ in links}
    return {name: depth[name] if name in sources else last for name in nodes}


def node_sizes(nodes: Sequence[str], links: Mapping[tuple[str, str], float]) -> dict[str, float]:
    """A node's size: the larger of what flows into it and what flows out of it, in the links' unit."""
    into: dict[str, float] = defaultdict(float)
    out: dict[str, float] = defaultdict(float)
    for (source, target), value in links.items():
        out[source] += value
        into[target] += value
    return {name: max(into[name], out[name]) for name in nodes}


def vertical_positions(nodes: Sequence[str], links: Mapping[tuple[str, str], float], column: Mapping[str, int],
                       height_px: float, pad_px: float,
                       line_px: Mapping[str, float] | None = None) -> tuple[dict[str, float], dict[str, float]]:
    """Top and height of every node, px from the diagram's top, as d3-sankey (which plotly.js draws with) lays them
    out: sizes scaled so that the fullest column fills the height with ``pad_px`` between its nodes; the nodes of
    each column stacked in the order given, then ``RELAXATIONS`` times moved part of the way to the size-weighted
    middle of the nodes they link to (right to left, then left to right) and kept apart.

    ``line_px`` gives the labelled nodes' line height: two such nodes of a column are kept far enough apart, besides,
    that their labels do not overlap (plotly.js then leaves them where they are)."""
    size = node_sizes(nodes, links)
    members: dict[int, list[str]] = defaultdict(list)
    for name in nodes:
        members[column[name]].append(name)
    scale = min((height_px - (len(names) - 1) * pad_px) / max(sum(size[n] for n in names), 1e-300)
                for names in members.values())
    height = {name: size[name] * scale for name in nodes}
    top = {name: float(i) for names in members.values() for i, name in enumerate(names)}
    into: dict[str, list[tuple[str, float]]] = defaultdict(list)
    out: dict[str, list[tuple[str, float]]] = defaultdict(list)
    for (source, target), value in links.items():
        out[source].append((target, value))
        into[target].append((source, value))
    order = sorted(members)
    lines = line_px or {}

    def relax(sweep: list[int], neighbours: Mapping[str, list[tuple[str, float]]], alpha: float) -> None:
        for c in sweep:
            for name in members[c]:
                if neighbours[name]:
                    middle = (sum((top[other] + height[other] / 2) * value for other, value in neighbours[name])
                              / sum(value for _, value in neighbours[name]))
                    top[name] += (middle - top[name] - height[name] / 2) * alpha
        for c in order:
            _keep_apart(members[c], top, height, height_px, pad_px, lines)

    for c in order:
        _keep_apart(members[c], top, height, height_px, pad_px, lines)
    alpha = 1.0
    for _ in range(RELAXATIONS):
        alpha *= RELAXATION_DECAY
        relax(order[::-1], out, alpha)
        relax(order, into, alpha)
    return top, height


def _keep_apart(names: list[str], top: dict[str, float], height: Mapping[str, float], height_px: float,
                pad_px: float, line_px: Mapping[str, float]) -> None:
    """Nodes of one column in order of their tops, pushed down so that ``pad_px`` separates them (and the lines of
    two labelled neighbours, ``line_px``, do not overlap, if the column then still fits), then up from the bottom
    where the last would leave the diagram (d3-sankey's collision rule)."""
    names.sort(key=lambda name: top[name])

    def gap(above: str, below: str, lines: Mapping[str, float]) -> float:
        both = (lines[above] + lines[below]) / 2 if above in lines and below in lines else 0.0
        return max(pad_px, both - (height[above] + height[below]) / 2)

    if not names:
        return
    if sum(height[n] for n in names) + sum(gap(a, b, line_px) for a, b in zip(names, names[1:])) > height_px:
        line_px = {}
    top[names[0]] = max(top[names[0]], 0.0)
    for above, below in zip(names, names[1:]):
        top[below] = max(top[below], top[above] + height[above] + gap(above, below, line_px))
    top[names[-1]] = min(top[names[-1]], height_px - height[names[-1]])
    for above, below in zip(names[-2::-1], names[::-1]):
        top[above] = min(top[above], top[below] - gap(above, below, line_px) - height[above])


def _line(name: str, top: Mapping[str, float], height: Mapping[str, float], line_px: float) -> tuple[float, float]:
    """Top and bottom of the line of ``name``'s label, centred on its node, px."""
    middle = top[name] + height[name] / 2
    return middle - line_px / 2, middle + line_px / 2


def clear_of_the_labels_ahead(column: Mapping[str, int], labels: Mapping[str, str], top: dict[str, float],
                              height: Mapping[str, float], font_px: float, thickness_px: float, width_px: float,
                              height_px: float, pad_px: float) -> None:
    """Move a labelled node, by at most ``MOVE_LINES`` lines, to where its label shares no line with the nodes and
    labels further right that it would reach with the columns evenly spaced over ``width_px`` (two labels on one
    line, such as the generator's and the aerodynamic drag's across the last gap, need the room of both); columns
    from the right, each then kept apart again. Changes ``top`` in place."""
    last = max(column.values(), default=0)
    if last == 0:
        return
    half, line = thickness_px / 2, LINE_EM * font_px
    centre = {c: half + c * (width_px - thickness_px) / last for c in range(last + 1)}
    wide = {n: label_px(labels[n], font_px) + LABEL_GAP_PX if labels[n] else 0.0 for n in column}

    def occupied(v: str) -> list[tuple[float, float, float, float]]:
        """v's node and label as (left, right, top, bottom), px."""
        x = centre[column[v]]
        parts = [(x - half, x + half, top[v], top[v] + height[v])]
        if wide[v]:
            left = x - half - wide[v] if column[v] == last else x + half
            parts.append((left, left + wide[v], *_line(v, top, height, line)))
        return parts

    lines = {n: line for n in column if labels[n]}
    for c in range(last - 1, -1, -1):
        names = [n for n in column if column[n] == c]
        for u in (n for n in names if labels[n]):
            start, end = centre[c] + half, centre[c] + half + wide[u]
            ahead = [(low, high) for v in column if column[v] > c
                     for left, right, low, high in occupied(v) if left < end and start < right]
            middle = top[u] + height[u] / 2
            clear = [y for y in [middle, *(low - line / 2 for low, _ in ahead), *(high + line / 2 for _, high in ahead)]
                     if all(y + line / 2 <= low or high <= y - line / 2 for low, high in ahead)
                     and abs(y - middle) <= MOVE_LINES * line and height[u] / 2 <= y <= height_px - height[u] / 2]
            if clear:
                top[u] = min(clear, key=lambda y: abs(y - middle)) - height[u] / 2
        _keep_apart(names, top, height, height_px, pad_px, lines)


def column_centres_px(column: Mapping[str, int], labels: Mapping[str, str], top: Mapping[str, float],
                      height: Mapping[str, float], font_px: float, thickness_px: float,
                      spacing_px: float = 0.0) -> dict[int, float]:
    """Centre of every column, px from the diagram's left: column c at ``spacing_px`` times c from the first, or
    further right where the labels need it (with no spacing, each column as near the one before as they allow).

    A label that shares a line with a node or label further right keeps ``LABEL_GAP_PX`` clear of it, and a label
    of the last column (written to the left of its node; the others are to the right) keeps as clear of the nodes
    it shares a line with. Columns stand at least a node and a gap apart."""
    last = max(column.values(), default=0)
    half = thickness_px / 2

    def line(name: str) -> tuple[float, float]:
        return _line(name, top, height, LINE_EM * font_px)

    def bar(name: str) -> tuple[float, float]:
        return top[name], top[name] + height[name]

    def meet(a: tuple[float, float], b: tuple[float, float]) -> bool:
        return a[0] < b[1] and b[0] < a[1]

    width = {name: label_px(labels[name], font_px) + LABEL_GAP_PX if labels[name] else 0.0 for name in column}
    x = {0: half}
    for d in range(1, last + 1):
        x[d] = max(half + d * spacing_px, x[d - 1] + thickness_px + LABEL_GAP_PX)
        for v in (name for name in column if column[name] == d):
            # Where v's label starts, from v's centre: to its left in the last column, past its node elsewhere.
            v_label = -half - width[v] if d == last else half
            for u in (name for name in column if column[name] < d and width[name]):
                reach = x[column[u]] + half + width[u]
                if meet(line(u), bar(v)):
                    x[d] = max(x[d], reach + half)
                if width[v] and meet(line(u), line(v)):
                    x[d] = max(x[d], reach - v_label)
            if d == last and width[v]:
                for u in (name for name in column if column[name] < d and meet(line(v), bar(name))):
                    x[d] = max(x[d], x[column[u]] + 2 * half + width[v])
    return x


def node_positions(nodes: Sequence[str], links: Mapping[tuple[str, str], float], labels: Sequence[str],
                   height_px: float, pad_px: float, font_px: float,
                   thickness_px: float) -> tuple[list[float], list[float]]:
    """``node.x`` and ``node.y`` for plotly.js: every node's centre as a share of the diagram's width and height
    (y from the top), in the order of ``nodes``; ``labels`` are the nodes' labels ('' for none), ``height_px`` the
    diagram's height, ``pad_px`` the space between nodes of a column, ``font_px`` the labels' size and
    ``thickness_px`` the nodes' width.

    The columns are placed for a diagram ``DESIGN_WIDTH_PX`` wide (wider, it spreads out in proportion), the first
    and the last at its edges: evenly spaced where the labels allow (``column_centres_px``); where they need more
    room, as much nearer to the tightest spacing they allow as it takes; where even that is too wide, at the
    tightest spacing squeezed to the width."""
    column = columns(nodes, links)
    label = dict(zip(nodes, labels))
    line = {name: LINE_EM * font_px for name in nodes if label[name]}
    top, height = vertical_positions(nodes, links, column, height_px, pad_px, line)
    clear_of_the_labels_ahead(column, label, top, height, font_px, thickness_px, DESIGN_WIDTH_PX, height_px, pad_px)
    last = max(column.values(), default=0)
    if last == 0:
        x = {0: 0.5}
    else:
        half = thickness_px / 2
        room = DESIGN_WIDTH_PX - thickness_px
        tight, even = (column_centres_px(column, label, top, height, font_px, thickness_px, spacing)
                       for spacing in (0.0, room / last))
        # Between two placements that keep the labels apart, any placement does: the constraints are linear.
        share = min(max((room + half - tight[last]) / (even[last] - tight[last]), 0.0), 1.0) \
            if even[last] > tight[last] else 1.0
        centre = {c: tight[c] + share * (even[c] - tight[c]) for c in tight}
        squeeze = min(room / (centre[last] - half), 1.0)
        x = {c: (half + (at - half) * squeeze) / DESIGN_WIDTH_PX for c, at in centre.items()}
    return ([x[column[name]] for name in nodes],
            [min(max((top[name] + height[name] / 2) / height_px, EDGE), 1 - EDGE) for name in nodes])
