"""validation/repeats.py: runs repeated in turn, each run's median wall time kept."""
from __future__ import annotations

import pytest
from ddaframe_validation.repeats import round_robin


def test_runs_are_repeated_in_turn_and_keep_their_median_wall_time():
    order, walls = [], {"a": iter([3.0, 1.0, 2.0]), "b": iter([9.0, 7.0, 8.0]), "c": iter([50.0])}

    def call(name):
        def run():
            order.append(name)
            return {"name": name, "steps": 10, "wall_s": next(walls[name])}
        return run
    out = round_robin([call("a"), call("b"), call("c")], 3, rerun=lambda first: first["wall_s"] < 20)
    assert order == ["a", "b", "c", "a", "b", "a", "b"]     # in turn; the long run c once
    assert [r["wall_s"] for r in out] == [2.0, 8.0, 50.0]
    assert out[0]["walls"] == [3.0, 1.0, 2.0] and out[2]["walls"] == [50.0]


def test_an_even_count_keeps_the_lower_median():
    walls = iter([4.0, 1.0])
    out = round_robin([lambda: {"steps": 1, "wall_s": next(walls)}], 2)
    assert out[0]["wall_s"] == 1.0


def test_a_repeat_that_differs_is_an_error():
    steps = iter([10, 11])
    with pytest.raises(RuntimeError, match="steps"):
        round_robin([lambda: {"steps": next(steps), "wall_s": 1.0}], 2)
