import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from seeask.pomdp.belief import description_likelihood, update
from seeask.probability import FLOOR, normalize

weights = arrays(np.float64, st.integers(1, 12), elements=st.floats(0, 1e6, allow_nan=False))


@settings(max_examples=300, deadline=None)
@given(weights)
def test_normalize_is_a_positive_distribution(w):
    p = normalize(w)
    assert abs(p.sum() - 1) < 1e-12 and np.all(p >= FLOOR * 0.99)


@settings(max_examples=300, deadline=None)
@given(
    st.integers(1, 10).flatmap(
        lambda n: st.tuples(
            arrays(np.float64, n, elements=st.floats(0, 1)),
            st.lists(arrays(np.float64, n, elements=st.floats(0, 1)), max_size=8),
        )
    )
)
def test_updates_keep_the_belief_a_positive_distribution(args):
    belief, evidence = args
    b = normalize(belief)
    for z in evidence:
        b = update(b, z)
        assert abs(b.sum() - 1) < 1e-9 and np.all(b > 0)


def test_a_wrong_no_is_recoverable():
    b = normalize(np.array([0.5, 0.5]))
    wrong_no = description_likelihood(
        np.array([0.0, 1.0]), user_error=0.05
    )  # "not that one" about the target
    b = update(b, wrong_no)
    assert b[0] < 0.1
    for _ in range(3):  # the user then describes the target three times
        b = update(b, description_likelihood(np.array([1.0, 0.0]), user_error=0.05))
    assert b[0] > 0.9


@given(st.floats(min_value=0.0, max_value=1.0, allow_nan=False))
def test_a_shown_percentage_never_looks_surer_than_the_belief(p):
    from seeask.probability import percent

    shown = percent(p)
    if shown == "<1%":
        assert 0 < p < 0.01
    else:
        assert int(shown.removesuffix("%")) <= p * 100 + 1e-6 < int(shown.removesuffix("%")) + 1
    assert percent(0.495) == "49%" and percent(0.996) == "99%" and percent(1.0) == "100%"
