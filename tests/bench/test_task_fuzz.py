"""Mutated task files through load_task: a task or one InputError, never another exception."""

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from haisor_bench.bench import load_task
from haisor_bench.errors import InputError
from tests.conftest import fuzz_case

TASK = {"generator": "designer", "rooms": ["bedroom"], "scenes": 3, "seed": 1,
        "env": {"steps": 20, "manip": "kinematic", "step_size": 0.1, "max_objects": 24},
        "reward": {"collision": True, "free_space_weight": 15.0},
        "physics": {"timestep": 0.01}, "trial": {"max_time": 3.0}, "agent": {"choice": "deepest"}}

ODD = st.one_of(st.none(), st.booleans(), st.integers(-10 ** 30, 10 ** 30), st.floats(),
                st.text(max_size=20), st.lists(st.integers(), max_size=3), st.dictionaries(st.text(max_size=5),
                                                                                          st.integers(), max_size=2))


def _toml(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)  # inf and nan are TOML too
    if isinstance(value, str):
        return '"' + value.encode("unicode_escape").decode().replace('"', '\\"') + '"'
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return "{" + ", ".join(f'"{k}" = {_toml(v)}' for k, v in value.items()) + "}"


def _document(task) -> str:
    lines = [f"{k} = {_toml(v)}" for k, v in task.items() if not isinstance(v, dict) and v is not None]
    for k, v in task.items():
        if isinstance(v, dict):
            lines += [f"[{k}]"] + [f'"{kk}" = {_toml(vv)}' for kk, vv in v.items() if vv is not None]
    return "\n".join(lines) + "\n"


KEYS = [(k,) for k in TASK] + [(k, kk) for k, v in TASK.items() if isinstance(v, dict) for kk in v] + \
    [("extra",), ("env", "extra")]


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutations=st.lists(st.tuples(st.sampled_from(KEYS), ODD), min_size=1, max_size=3), cut=st.integers(0, 30))
def test_a_mutated_task_file_is_a_task_or_one_input_error(tmp_path, mutations, cut):
    task = {k: dict(v) if isinstance(v, dict) else v for k, v in TASK.items()}
    for key, value in mutations:
        node = task
        for part in key[:-1]:
            node = node.setdefault(part, {}) if isinstance(node.get(part), dict) else node
        node[key[-1]] = value
    text = _document(task)
    path = tmp_path / "fuzz.toml"
    path.write_text(text[: len(text) - cut] if cut else text)
    with fuzz_case("task files") as case:
        try:
            load_task(path)
        except InputError as exc:  # anything else fails the test
            case.rejected()
            message = str(exc)
            assert message.startswith(f"{path}: ") and "\n" not in message
