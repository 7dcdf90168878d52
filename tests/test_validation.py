import numpy as np
import pytest

from jerklib.errors import InputError
from jerklib.validation import integer_in


@pytest.mark.parametrize("value", [1, 5, np.int64(3)])
def test_integer_in_accepts_integers_within_the_range(value):
    assert integer_in(value, "starts", 1, 5) == value
    assert type(integer_in(value, "starts", 1, 5)) is int


@pytest.mark.parametrize("value", [0, 6, 2.0, True, "2", None])
def test_integer_in_names_the_field_and_the_range(value):
    with pytest.raises(InputError, match="^starts must be an integer from 1 to 5, got "):
        integer_in(value, "starts", 1, 5)
