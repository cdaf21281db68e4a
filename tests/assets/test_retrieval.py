import numpy as np
import pytest

from haisor_bench.assets import AssetLibrary, Retriever


@pytest.fixture(scope="module")
def retriever(library):
    return Retriever(library)


def test_rank_is_sorted_and_within_the_category(retriever, library):
    ranked = retriever.rank("nightstand", (0.5, 0.55, 0.45))
    assert [m for m, _ in ranked] != [] and {m for m, _ in ranked} == set(library.ids_of("nightstand"))
    scores = [s for _, s in ranked]
    assert scores == sorted(scores) and all(s > 0 for s in scores)


def test_shape_and_proportion_decide_the_rank(retriever):
    # A tall narrow box is closest to the single-door wardrobe; a wide one to a wide model.
    assert retriever.rank("wardrobe", (0.6, 1.9, 0.6))[0][0] == "wardrobe-04"
    assert retriever.rank("wardrobe", (1.8, 2.2, 0.66))[0][0] in ("wardrobe-05", "wardrobe-02")


def test_pick_is_deterministic_for_a_seed(retriever):
    picks = [retriever.pick("dresser", (1.0, 0.8, 0.5), np.random.default_rng(7)) for _ in range(3)]
    assert len(set(picks)) == 1
    fresh = Retriever(AssetLibrary())
    assert fresh.pick("dresser", (1.0, 0.8, 0.5), np.random.default_rng(7)) == picks[0]
    spread = {retriever.pick("dresser", (1.0, 0.8, 0.5), np.random.default_rng(s)) for s in range(40)}
    assert len(spread) >= 3


def test_top_k_limits_the_choice(library):
    retriever = Retriever(library, top_k=1)
    best = retriever.rank("chair", (0.45, 0.9, 0.5))[0][0]
    assert {retriever.pick("chair", (0.45, 0.9, 0.5), np.random.default_rng(s)) for s in range(10)} == {best}


def test_no_model_of_a_category(fixtures):
    retriever = Retriever(AssetLibrary(fixtures / "partnet_mobility"))
    assert retriever.pick("sofa", (2.0, 0.8, 0.9), np.random.default_rng(0)) is None
