"""Bad arguments to the Model's Python API (model.py): a state of another scene, changes to a
scene in the wrong form, an output grid of no steps, a callback that is not a function. Each
is one ``SceneError`` line naming what does not fit, and the model is left as it was."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import SCENES
from ddaframe import Model, SceneError, checkpoint

COLLISION = SCENES / "two_disc_collision.yaml"
#: the collision with error-controlled steps (a step controller in its state)
CONTROLLED = ["time.tolerance=1e-2", "time.steps=null", "time.end=0.01",
              "integrator=generalized_alpha"]
#: the collision without contact laws (its probes need them)
NO_CONTACTS = [("contact", None), ("probes", [])]


def _one_line(err: pytest.ExceptionInfo) -> str:
    text = str(err.value)
    assert "\n" not in text
    return text


@pytest.fixture(scope="module")
def collision():
    return Model.from_yaml(COLLISION)


@pytest.mark.parametrize("other, words", [
    ((SCENES / "wave_1d.yaml", ()), ["discs.position has shape (12, 2)", "this model's (2, 2)"]),
    ((COLLISION, CONTROLLED), ["the state is of error-controlled steps ('stepping')"]),
    ((COLLISION, NO_CONTACTS), ["the state has no contact state ('contacts')",
                                "this model has contact laws"]),
])
def test_a_state_of_another_scene_is_refused_naming_what_differs(collision, other, words):
    # guards: a state of another disc count, of error-controlled steps or without contacts
    # raised numpy's broadcast error, or was loaded silently
    state = Model.from_yaml(*other).state_dict()
    before = collision.state_dict()
    with pytest.raises(SceneError) as err:
        collision.load_state_dict(state)
    text = _one_line(err)
    assert text.startswith("load_state_dict: ") and "allowed: a state_dict() of a model built" in text
    for word in words:
        assert word in text, text
    np.testing.assert_array_equal(collision.state.position, before["discs"]["position"])


@pytest.mark.parametrize("receiver, words", [
    (CONTROLLED, ["the state is of steps of dt (no 'stepping')", "time.tolerance"]),
    (NO_CONTACTS, ["the state has a contact state ('contacts')", "no contact laws"]),
])
def test_a_state_lacking_or_holding_a_part_the_model_has_not_is_refused(collision, receiver, words):
    # guards: a fixed-step state into an error-controlled model raised KeyError 'stepping';
    # a state with contacts into a model without contact laws was accepted silently
    model = Model.from_yaml(COLLISION, receiver)
    with pytest.raises(SceneError) as err:
        model.load_state_dict(collision.state_dict())
    for word in words:
        assert word in _one_line(err)


@pytest.mark.parametrize("state, words", [
    ({}, ["the state has no 'discs'"]),
    (3, ["the state is of type int, not a mapping"]),
])
def test_a_state_that_is_no_state_dict_is_refused(collision, state, words):
    # guards: an empty or foreign state raised KeyError 'discs' (or a TypeError)
    with pytest.raises(SceneError) as err:
        collision.load_state_dict(state)
    for word in words:
        assert word in _one_line(err)


def test_a_state_missing_a_disc_array_or_a_contact_field_is_refused(collision):
    # guards: the missing parts of a state raised KeyError after part of it was loaded
    state = collision.state_dict()
    state["discs"] = {k: v for k, v in state["discs"].items() if k != "rate"}
    with pytest.raises(SceneError) as err:
        collision.load_state_dict(state)
    assert "the state has no 'discs.rate'" in _one_line(err)
    state = collision.state_dict()
    state["contacts"] = {k: v for k, v in state["contacts"].items() if k != "verlet"}
    with pytest.raises(SceneError) as err:
        collision.load_state_dict(state)
    assert "contact state: no 'verlet'" in _one_line(err)


def test_from_yaml_takes_set_strings_and_pairs():
    # guards: "path=value" strings (the --set form) raised "too many values to unpack"
    assert Model.from_yaml(COLLISION, ["time.steps=3"]).steps_planned == 3
    assert Model.from_yaml(COLLISION, [("time.steps", 4)]).steps_planned == 4
    assert Model.from_yaml(COLLISION, {"time.steps": 5}).steps_planned == 5


@pytest.mark.parametrize("assignments, words", [
    ([3], ["assignments[0]: 3 is not a change", "(dotted path, value) pairs or 'path=value' strings"]),
    ("time.steps=3", ["assignments: 'time.steps=3' is not a list of changes"]),
    (["time.steps"], ["assignments[0] 'time.steps': expected key.path=value"]),
    ([("time.", 3)], ["assignments[0]: the key path 'time.' has an empty part"]),
])
def test_from_yaml_refuses_changes_in_another_form(assignments, words):
    # guards: changes that are neither pairs nor strings raised unpacking errors
    with pytest.raises(SceneError) as err:
        Model.from_yaml(COLLISION, assignments)
    for word in words:
        assert word in _one_line(err)


@pytest.mark.parametrize("every", [0, -2, 2.5, True])
def test_on_grid_refuses_a_grid_of_no_whole_steps(collision, every):
    # guards: on_grid(0) raised ZeroDivisionError
    with pytest.raises(SceneError) as err:
        collision.on_grid(every)
    assert f"on_grid: every must be a whole number >= 1 (steps of dt); got {every!r}" == _one_line(err)


def test_a_state_with_a_value_that_is_not_finite_is_refused(collision):
    # guards: a NaN position was loaded, and the next step failed on it
    import copy
    state = copy.deepcopy(collision.state_dict())
    state["discs"]["position"][0, 0] = np.nan
    with pytest.raises(SceneError) as err:
        collision.load_state_dict(state)
    assert "discs.position holds a value that is not finite" in _one_line(err)
    assert np.all(np.isfinite(collision.state.position))


@pytest.mark.parametrize("call", ["from_yaml None", "from_yaml 5", "from_dict base_dir", "from_dict source"])
def test_a_path_argument_that_is_not_a_path_is_one_line_naming_it(call):
    # guards: pathlib's TypeError "expected str, bytes or os.PathLike object, not int"
    from conftest import small_scene
    run = {"from_yaml None": lambda: Model.from_yaml(None), "from_yaml 5": lambda: Model.from_yaml(5),
           "from_dict base_dir": lambda: Model.from_dict(small_scene(), base_dir=5),
           "from_dict source": lambda: Model.from_dict(small_scene(), source=5)}[call]
    with pytest.raises(SceneError) as err:
        run()
    name = call.replace(" None", ": path").replace(" 5", ": path").replace("from_dict ", "from_dict: ")
    assert _one_line(err).startswith(f"{name}: ") and "allowed: a str or pathlib.Path" in _one_line(err)


@pytest.mark.parametrize("call", ["step", "run"])
def test_a_count_of_steps_beyond_the_scenes_bound_is_refused(collision, call):
    # guards: step(10**30) was taken as a count (time.steps is at most 1e12)
    with pytest.raises(SceneError) as err:
        getattr(collision, call)(10**30)
    assert "must be a whole number >= 0 and <= 1e+12; got 1000000000000000000000000000000" in _one_line(err)
    assert collision.step_count == 0


def test_run_refuses_a_callback_that_is_not_callable_before_any_step():
    # guards: run(callback=3) raised TypeError after taking a step
    model = Model.from_yaml(COLLISION)
    with pytest.raises(SceneError) as err:
        model.run(2, callback=3)
    assert "run: callback is 3, not callable" in _one_line(err)
    assert model.step_count == 0


def test_the_count_of_unsettled_steps_is_part_of_the_state(tmp_path):
    """``Model.unsettled_steps`` (steps accepted at the open-close cap) goes with the state:
    a state_dict taken after such steps brings the count back, a state of an earlier release
    (without the key) loads as 0, and a value that is no count is refused."""
    model = Model.from_yaml(SCENES / "rockfall_case2.yaml", [("contact.detection.max_iterations", 1)])
    model.run(10)
    assert model.unsettled_steps > 0
    sd, count = model.state_dict(), model.unsettled_steps
    model.run(10)
    assert model.unsettled_steps > count
    model.load_state_dict(sd)
    assert model.unsettled_steps == count
    older = {k: v for k, v in sd.items() if k != "unsettled_steps"}
    model.load_state_dict(older)
    assert model.unsettled_steps == 0
    model.load_state_dict(sd)
    checkpoint.save(model, tmp_path)                # and through a checkpoint's file
    resumed = Model.from_yaml(SCENES / "rockfall_case2.yaml", [("contact.detection.max_iterations", 1)])
    checkpoint.restore(resumed, *checkpoint.latest(tmp_path))
    assert resumed.unsettled_steps == count
    for bad in (-1, 1.5, True, "3"):
        with pytest.raises(SceneError, match="unsettled_steps is .*, not a count"):
            model.load_state_dict(dict(sd, unsettled_steps=bad))
