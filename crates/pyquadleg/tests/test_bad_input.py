"""Property tests (hypothesis): any malformed array, anywhere, is a ValueError naming it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import pyquadleg as ql

# The functions and their array arguments, as the parametrized bad-input tests list them.
from leg_calls import CALLS, LEG  # noqa: E402

finite = st.floats(-10, 10, allow_nan=False)
bad_value = st.sampled_from([np.nan, np.inf, -np.inf])


@st.composite
def wrong_shapes(draw):
    ndim = draw(st.integers(0, 3))
    shape = tuple(draw(st.lists(st.integers(0, 5), min_size=ndim, max_size=ndim)))
    if shape in ((3,),) or (len(shape) == 2 and shape[1] == 3):
        shape = shape + (2,)
    return np.zeros(shape)


@st.composite
def non_finite(draw):
    """A (3,) or (N, 3) array with one NaN or infinite entry somewhere."""
    single = draw(st.booleans())
    rows = 1 if single else draw(st.integers(1, 6))
    array = np.array(draw(st.lists(finite, min_size=3 * rows, max_size=3 * rows))).reshape(rows, 3)
    array[draw(st.integers(0, rows - 1)), draw(st.integers(0, 2))] = draw(bad_value)
    return array[0] if single else array


@settings(max_examples=300, deadline=None)
@given(name=st.sampled_from(sorted(CALLS)), position=st.integers(0, 2), bad=st.one_of(wrong_shapes(), non_finite()))
def test_any_bad_array_is_a_value_error_naming_the_argument(name, position, bad):
    arguments = CALLS[name]
    position %= len(arguments)
    args = [np.zeros(3)] * len(arguments)
    args[position] = bad
    with pytest.raises(ValueError, match=rf"\b{arguments[position]}\b"):
        getattr(LEG, name)(*args)


@settings(max_examples=200, deadline=None)
@given(
    field=st.sampled_from(["d1", "a2", "a3", "m1", "m2", "m3", "friction_smoothing"]),
    value=st.one_of(st.floats(max_value=0.0), st.just(np.nan), st.just(np.inf)),
)
def test_any_invalid_scalar_parameter_is_a_value_error_naming_it(field, value):
    with pytest.raises(ValueError, match=field):
        ql.LegParams(**{field: value})


@settings(max_examples=100, deadline=None)
@given(text=st.text(min_size=1, max_size=12).filter(lambda s: s not in ("full", "simplified")))
def test_any_unknown_model_name_is_a_value_error(text):
    with pytest.raises(ValueError, match="model"):
        LEG.forward_dynamics(np.zeros(3), np.zeros(3), np.zeros(3), model=text)
