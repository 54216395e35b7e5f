"""``plan`` given something that is neither a Scenario nor a C-space: a scenario's name, say, as the CLI takes it."""

from __future__ import annotations

import pytest

from motionlab import plan
from motionlab.geometry.errors import InputError


@pytest.mark.parametrize(
    ("problem", "shown"),
    [("narrow_passage", "the string 'narrow_passage'"), (42, "the number 42"), (None, "None")],
)
def test_plan_says_what_it_takes_instead_of_asking_for_a_start_and_goal(problem: object, shown: str) -> None:
    with pytest.raises(InputError) as caught:
        plan(problem, "rrtconnect", 1.0)  # type: ignore[arg-type]
    message = str(caught.value)
    assert message.startswith(f"cspace: {type(problem).__name__} lacks low, high, is_valid, is_motion_valid, sample")
    assert "Scenario (builtin_scenario, load_scenario, resolve_scenario)" in message and message.endswith(f"not {shown}")
    assert "start=" not in message

