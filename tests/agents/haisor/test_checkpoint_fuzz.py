"""Damaged HAISOR checkpoints through the loader: a network with finite weights or one
InputError naming the file, never another exception."""

import torch
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from haisor_bench.agents.haisor.agent import qnet_checkpoint
from haisor_bench.agents.haisor.qnet import load_qnet
from haisor_bench.errors import InputError
from tests.conftest import fuzz_case

SHIPPED = qnet_checkpoint("haisor", "bedroom").read_bytes()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(cut=st.one_of(st.none(), st.integers(0, len(SHIPPED))),
       flips=st.lists(st.tuples(st.integers(0, len(SHIPPED) - 1), st.integers(1, 255)), max_size=8))
def test_a_damaged_checkpoint_is_a_network_or_one_input_error(tmp_path, cut, flips):
    data = bytearray(SHIPPED if cut is None else SHIPPED[:cut])
    for at, mask in flips:
        if at < len(data):
            data[at] ^= mask
    path = tmp_path / "haisor-bedroom.pt"
    path.write_bytes(bytes(data))
    with fuzz_case("HAISOR checkpoints") as case:
        try:
            net, _ = load_qnet(path)
        except InputError as exc:
            case.rejected()
            assert str(exc).startswith(f"{path}: ") and "\n" not in str(exc)
        else:
            assert all(torch.isfinite(p).all() for p in net.parameters())
