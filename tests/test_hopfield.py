# SPDX-License-Identifier: MIT
"""Golden Hopfield model: equation 6, the paper's Figure 10 decisions, Negnevitsky's example.

Expected values are worked out by hand (comments show the arithmetic) or taken from the
published example, never from the code under test.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from octofuzz.golden.hopfield import (
    MODES,
    all_ternary_vectors,
    decode_ternary_codes,
    encode_ternary,
    hopfield_weights,
    hopfield_weights_float,
    recall,
    recall_batch_raw,
    recall_float,
)
from octofuzz.golden.hopfield_spec import load_hopfield_spec, parse_hopfield_spec


@pytest.fixture(scope="module")
def paper():
    return load_hopfield_spec("hopfield-paper")


def make_spec(memories, max_iterations=8, name="t"):
    doc = {
        "hopfield": {
            "name": name,
            "neurons": len(memories[0]),
            "memories": [list(m) for m in memories],
            "max_iterations": max_iterations,
        }
    }
    return parse_hopfield_spec(doc, source="test")


def test_paper_spec_is_figure_9_network(paper):
    assert paper.name == "hopfield-paper"
    assert paper.neurons == 3
    assert paper.memories == ((1, -1, 1), (-1, 1, -1))


def test_paper_weights_by_equation_6(paper):
    # V1 V1^T = [[1,-1,1],[-1,1,-1],[1,-1,1]]; V2 = -V1 gives the same; sum - 2*I:
    expected = [[0, -2, 2], [-2, 0, -2], [2, -2, 0]]
    assert hopfield_weights(paper).tolist() == expected
    assert hopfield_weights_float(paper).tolist() == expected


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("memory", [(1, -1, 1), (-1, 1, -1)])
def test_fundamental_memory_recognised_in_one_iteration(paper, memory, mode):
    result = recall(paper, memory, mode=mode)
    assert result.state == memory
    assert result.iterations == 1
    assert result.converged
    assert result.repaint == []


# Figure 10: partial vectors settle on the nearest memory (1, -1, 1). By hand, sync:
#   [0,-1,1]: net = W x = [0+2+2, 0+0-2, 0+2+0] = [4,-2,2] -> [1,-1,1]; next step: no change.
#   [1,0,1]:  net = [0+0+2, -2+0-2, 2+0+0] = [2,-4,2]  -> [1,-1,1].
#   [1,-1,0]: net = [0+2+0, -2+0+0, 2+2+0] = [2,-2,4]  -> [1,-1,1].
# One iteration changes the state, the second confirms it: 2 iterations.
FIGURE_10 = [
    ((0, -1, 1), [(0, "white")]),
    ((1, 0, 1), [(1, "black")]),
    ((1, -1, 0), [(2, "white")]),
]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(("vector", "repaint"), FIGURE_10)
def test_partial_vector_settles_on_nearest_memory(paper, vector, repaint, mode):
    result = recall(paper, vector, mode=mode)
    assert result.state == (1, -1, 1)
    assert result.iterations == 2
    assert result.converged
    assert result.repaint == repaint


def test_zero_net_input_keeps_previous_state(paper):
    # W @ [0,0,0] = 0 for every neuron: nothing changes, an all-erased curb stays unknown.
    result = recall(paper, (0, 0, 0))
    assert (result.state, result.iterations, result.converged, result.repaint) == (
        (0, 0, 0),
        1,
        True,
        [],
    )


def test_sync_oscillation_is_capped_and_flagged(paper):
    # [-1,-1,0]: net = [0+2+0, 2+0+0, -2+2+0] = [2,2,0] -> [1,1,0]
    # [1,1,0]:   net = [0-2+0, -2+0+0, 2-2+0] = [-2,-2,0] -> [-1,-1,0]: period 2.
    # After 8 (even) iterations the state is the input again; no decision is made.
    result = recall(paper, (-1, -1, 0), mode="sync")
    assert result.state == (-1, -1, 0)
    assert result.iterations == paper.max_iterations == 8
    assert not result.converged
    assert result.repaint == []


def test_async_breaks_the_oscillation_in_fixed_order(paper):
    # sweep 1: n0 net = 0+2+0 = 2 -> 1  => (1,-1,0); n1 net = -2+0+0 = -2 -> -1;
    #          n2 net = 2+2+0 = 4 -> 1 => (1,-1,1); sweep 2 changes nothing.
    result = recall(paper, (-1, -1, 0), mode="async")
    assert result.state == (1, -1, 1)
    assert result.iterations == 2
    assert result.converged
    assert result.repaint == [(0, "white"), (2, "white")]


def test_iteration_cap_of_one_flags_a_changing_vector():
    spec = make_spec([(1, -1, 1), (-1, 1, -1)], max_iterations=1)
    result = recall(spec, (0, -1, 1))
    assert (result.state, result.iterations, result.converged, result.repaint) == (
        (1, -1, 1),
        1,
        False,
        [],
    )


# Negnevitsky (2002), "Artificial Intelligence: A Guide to Intelligent Systems", section on
# the Hopfield network: three neurons, memories Y1 = (1,1,1), Y2 = (-1,-1,-1), threshold 0.
# Published: W = Y1 Y1^T + Y2 Y2^T - 2I = [[0,2,2],[2,0,2],[2,2,0]]; W Y1 = (4,4,4) so
# sign gives Y1 back (and Y2 likewise): both memories are stable. The other six states are
# unstable; (1,1,1) attracts (-1,1,1), (1,-1,1), (1,1,-1) and (-1,-1,-1) attracts
# (-1,-1,1), (-1,1,-1), (1,-1,-1), each in one update followed by a confirming one.
NEGNEVITSKY_W = [[0, 2, 2], [2, 0, 2], [2, 2, 0]]
NEGNEVITSKY_ATTRACTION = {
    (-1, 1, 1): (1, 1, 1),
    (1, -1, 1): (1, 1, 1),
    (1, 1, -1): (1, 1, 1),
    (-1, -1, 1): (-1, -1, -1),
    (-1, 1, -1): (-1, -1, -1),
    (1, -1, -1): (-1, -1, -1),
}


@pytest.fixture(scope="module")
def negnevitsky():
    return make_spec([(1, 1, 1), (-1, -1, -1)], name="negnevitsky")


def test_negnevitsky_weights(negnevitsky):
    w = hopfield_weights(negnevitsky)
    assert w.tolist() == NEGNEVITSKY_W
    assert (w @ np.array([1, 1, 1])).tolist() == [4, 4, 4]
    assert (w @ np.array([-1, -1, -1])).tolist() == [-4, -4, -4]


@pytest.mark.parametrize("mode", MODES)
def test_negnevitsky_memories_are_stable(negnevitsky, mode):
    for memory in [(1, 1, 1), (-1, -1, -1)]:
        result = recall(negnevitsky, memory, mode=mode)
        assert (result.state, result.iterations, result.converged) == (memory, 1, True)


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize(("probe", "memory"), sorted(NEGNEVITSKY_ATTRACTION.items()))
def test_negnevitsky_single_error_states_are_attracted(negnevitsky, probe, memory, mode):
    result = recall(negnevitsky, probe, mode=mode)
    assert result.state == memory
    assert result.converged
    assert result.iterations == 2  # one correcting update + the confirming one
    (flipped,) = [i for i in range(3) if probe[i] != memory[i]]
    assert result.repaint == [(flipped, "white" if memory[0] == 1 else "black")]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("name", ["hopfield-paper", "hopfield-n8"])
def test_float_and_integer_models_agree(name, mode):
    spec = load_hopfield_spec(name)
    x = all_ternary_vectors(spec.neurons)
    if len(x) > 400:  # the float model is a naive loop: a fixed sample is enough
        x = x[np.random.default_rng(6).choice(len(x), 400, replace=False)]
    batch = recall_batch_raw(spec, x, mode=mode)
    for r, vector in enumerate(x):
        ref = recall_float(spec, vector.tolist(), mode=mode)
        assert ref.state == tuple(batch.state_raw[r].tolist())
        assert ref.iterations == batch.iterations[r]
        assert ref.converged == batch.converged[r]
        assert [i for i, _ in ref.repaint] == np.flatnonzero(batch.repaint_mask[r]).tolist()
        assert [i for i, c in ref.repaint if c == "white"] == np.flatnonzero(
            batch.white_mask[r]
        ).tolist()


def test_builtin_test_networks_store_their_memories():
    for name in ["hopfield-n8", "hopfield-n16"]:
        spec = load_hopfield_spec(name)
        for mode in MODES:
            batch = recall_batch_raw(spec, np.array(spec.memories), mode=mode)
            assert batch.converged.all() and (batch.iterations == 1).all()
            assert batch.state_raw.tolist() == [list(m) for m in spec.memories]


def sign_keep(net, s):
    return 1 if net > 0 else (-1 if net < 0 else s)


@settings(max_examples=60, deadline=None)
@given(
    memories=st.integers(2, 7).flatmap(
        lambda n: st.lists(
            st.lists(st.sampled_from([-1, 1]), min_size=n, max_size=n).map(tuple),
            min_size=1,
            max_size=3,
            unique=True,
        )
    ),
    data=st.data(),
)
def test_async_ends_on_a_fixed_point(memories, data):
    # Symmetric W with zero diagonal: an async sweep never raises the energy, so a
    # generous cap always converges; the end state must be left alone by the sign rule.
    n = len(memories[0])
    spec = make_spec(memories, max_iterations=4 * n + 4)
    vector = data.draw(st.lists(st.sampled_from([-1, 0, 1]), min_size=n, max_size=n))
    result = recall(spec, vector, mode="async")
    assert result.converged
    w = sum(np.outer(m, m) for m in memories) - len(memories) * np.eye(n, dtype=int)
    s = list(result.state)
    for i in range(n):
        assert sign_keep(int(w[i] @ np.array(s)), s[i]) == s[i]
    assert all(v != 0 for v, x in zip(s, vector, strict=True) if x != 0)
    assert [i for i, _ in result.repaint] == [i for i in range(n) if s[i] != vector[i]]


def test_ternary_encoding_by_hand():
    # neuron 0 = +1 -> 01, neuron 1 = -1 -> 11, neuron 2 = 0 -> 00: 0b00_11_01 = 13
    assert encode_ternary(np.array([[1, -1, 0], [0, 0, 0], [-1, -1, -1]])).tolist() == [
        13,
        0,
        0b111111,
    ]
    values, invalid = decode_ternary_codes([13, 0b100001], 3)
    assert values.tolist() == [[1, -1, 0], [1, 0, 0]]
    assert invalid.tolist() == [False, True]


def test_all_ternary_vectors_by_hand():
    assert all_ternary_vectors(2).tolist() == [
        [-1, -1],
        [-1, 0],
        [-1, 1],
        [0, -1],
        [0, 0],
        [0, 1],
        [1, -1],
        [1, 0],
        [1, 1],
    ]


@pytest.mark.parametrize(
    ("vector", "message"),
    [
        ((1, 0), "vector has 2 values, network 'hopfield-paper' has 3 neurons"),
        ((1, 2, 0), "vector[1] = 2: must be -1, 0 or 1"),
    ],
)
def test_bad_vector_is_refused(paper, vector, message):
    with pytest.raises(ValueError) as info:
        recall(paper, vector)
    assert str(info.value) == message


def test_bad_mode_is_refused(paper):
    with pytest.raises(ValueError, match="mode 'random': must be one of sync, async"):
        recall(paper, (1, 1, 1), mode="random")
