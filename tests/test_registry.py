import pytest

from haisor_bench.errors import InputError
from haisor_bench.registry import Registry


def test_register_get_and_describe():
    reg: Registry[type] = Registry("agent")

    @reg.register("heuristic")
    class Heuristic:
        """Rules 1-3 of the paper.

        More text."""

    assert reg.get("heuristic") is Heuristic
    assert reg.description("heuristic") == "Rules 1-3 of the paper."
    assert list(reg) == ["heuristic"] and "heuristic" in reg and len(reg) == 1


def test_typo_suggests_the_closest_name():
    reg: Registry[object] = Registry("generator")
    reg.add("designer", object())
    reg.add("atiss", object())
    with pytest.raises(InputError, match="did you mean 'atiss'"):
        reg.get("atis")


def test_duplicate_names_and_type_checks():
    def check(entry):
        if not isinstance(entry, type):
            raise TypeError("classes only")

    reg: Registry[type] = Registry("agent", check=check)
    reg.add("a", int)
    with pytest.raises(ValueError, match="already registered"):
        reg.add("a", float)
    with pytest.raises(TypeError):
        reg.add("b", 3)
