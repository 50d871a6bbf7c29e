"""Tests of the stroke direction and order rules (callitools.order)."""
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from callitools.order import (
    OrderParams,
    _is_top_right_dot,
    is_closed,
    order_strokes,
    orient_stroke,
    writing_start_first,
)
from callitools.strokes import Stroke

W = 12.0


def line(p, q, n=60, w0=W, w1=W):
    """A straight stroke from ``p`` to ``q`` whose width goes from ``w0`` to ``w1``."""
    t = np.linspace(0, 1, n)[:, None]
    pts = (1 - t) * np.asarray(p, float) + t * np.asarray(q, float)
    return Stroke(pts, np.linspace(w0, w1, n))


def polyline(*pts, n=40):
    parts = [line(a, b, n).points[:-1] for a, b in zip(pts[:-1], pts[1:])] + [np.asarray(pts[-1:], float)]
    xy = np.vstack(parts)
    return Stroke(xy, np.full(len(xy), W))


def test_direction_rules():
    # horizontal: left to right, whichever way it was traced
    assert orient_stroke(line((200, 50), (40, 55))).start[0] == 40
    # vertical: top to bottom
    assert orient_stroke(line((100, 200), (100, 40))).start[1] == 40
    # left-falling (丿): from the upper right down to the lower left
    s = orient_stroke(line((60, 200), (150, 60)))
    assert tuple(s.start) == (150, 60)
    # right-falling (捺) and dots: from the upper left
    assert tuple(orient_stroke(line((200, 200), (90, 90))).start) == (90, 90)
    # a rising stroke (提) that is thick at its lower-left end goes up to the right ...
    rising = line((150, 100), (60, 160), w0=5, w1=14)
    assert tuple(orient_stroke(rising).start) == (60, 160)
    # ... while the same line of even width is read as a left-falling stroke (top first)
    assert tuple(orient_stroke(line((150, 100), (60, 160))).start) == (150, 100)
    # folds start at their upper end: ㄱ (right, then down) and ㄴ (down, then right)
    assert tuple(orient_stroke(polyline((180, 180), (180, 50), (50, 50))).start) == (50, 50)
    assert tuple(orient_stroke(polyline((180, 180), (50, 180), (50, 50))).start) == (50, 50)


def test_a_ring_starts_at_its_top_and_goes_counter_clockwise():
    a = np.linspace(0, 2 * np.pi, 120)
    # traced clockwise on the page (y down), starting at the right
    ring = Stroke(np.column_stack([128 + 40 * np.cos(a), 128 + 40 * np.sin(a)]), np.full(120, W))
    assert is_closed(ring)
    s = orient_stroke(ring)
    assert abs(s.start[1] - 88) < 1 and abs(s.start[0] - 128) < 4  # the top
    assert s.points[5, 0] < s.points[0, 0]  # first to the left
    assert not is_closed(line((0, 0), (100, 0)))


def test_writing_start_first_matches_orient():
    s = line((200, 50), (40, 55))
    assert not writing_start_first(s)
    assert writing_start_first(orient_stroke(s))


def ordered(strokes):
    return [strokes[i] for i in order_strokes([orient_stroke(s) for s in strokes])]


def test_horizontal_before_vertical_where_they_cross():
    v, h = line((128, 40), (128, 220)), line((40, 128), (220, 128))
    assert order_strokes([v, h]) == [1, 0]  # 十: the horizontal first


def test_top_to_bottom_and_left_to_right():
    three = [line((40, y), (210, y)) for y in (200, 60, 130)]
    assert order_strokes(three) == [1, 2, 0]  # 三
    river = [line((x, 50), (x, 200)) for x in (190, 60, 125)]
    assert order_strokes(river) == [1, 2, 0]  # 川


def test_left_part_before_right_part_even_if_the_right_starts_higher():
    left = [line((40, 120), (90, 120)), line((65, 100), (65, 220))]
    right = [line((140, 30), (220, 30)), line((180, 30), (180, 220))]
    order = order_strokes(left + right)
    assert set(order[:2]) == {0, 1} and set(order[2:]) == {2, 3}
    # the left part's last stroke may rise into the right part (土 in 地): it still belongs to the left
    rising = line((40, 200), (172, 165), w0=14, w1=5)
    order = order_strokes([orient_stroke(s) for s in left + right + [rising]])
    assert set(order[:3]) == {0, 1, 4} and set(order[3:]) == {2, 3}


def test_shared_start_closed_frame_side_first_open_frame_top_first():
    side = line((60, 60), (60, 190))
    fold = polyline((60, 60), (190, 60), (190, 190))
    assert order_strokes([fold, side]) == [1, 0]  # 口: left side first
    long_side = line((60, 60), (50, 230))
    short_fold = polyline((60, 60), (190, 60), (190, 120))
    assert order_strokes([long_side, short_fold]) == [1, 0]  # 尸 / 卩: the top first


def test_top_right_dot_is_written_last():
    # 戈-like: a horizontal, a long stroke from the top left to the lower right, a short 丿, and a dot
    # in the top-right corner at the height of the long stroke's start
    strokes = [line((40, 100), (228, 100)), line((90, 30), (200, 225)), line((160, 150), (60, 220)),
               line((190, 35), (212, 57))]
    order = order_strokes(strokes)
    assert order[-1] == 3
    # the same short stroke as a 丿 (down to the left) is not a dot
    box = np.array([40.0, 30.0, 228.0, 225.0])
    assert _is_top_right_dot(strokes[3], strokes, box, W, OrderParams())
    pie = line((212, 35), (190, 57))
    assert not _is_top_right_dot(pie, strokes[:3] + [pie], box, W, OrderParams())


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(10, 240), st.floats(10, 240), st.floats(10, 240), st.floats(10, 240)),
                min_size=1, max_size=8))
def test_order_is_a_permutation_and_deterministic(segs):
    strokes = [orient_stroke(line((a, b), (c, d))) for a, b, c, d in segs if abs(a - c) + abs(b - d) > 1]
    order = order_strokes(strokes)
    assert sorted(order) == list(range(len(strokes)))
    assert order_strokes(strokes) == order


def test_params_are_frozen():
    p = OrderParams()
    try:
        p.same_row = 3.0
    except AttributeError:
        pass
    else:  # pragma: no cover
        raise AssertionError("OrderParams must be frozen")
