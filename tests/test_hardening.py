"""Library-side input hardening and resource caps (issue 14): every bad number or oversized
request fails where it enters, with one ``InputError`` line naming the field, before anything
large is allocated."""

import pytest

from jerklib import resources
from jerklib.errors import InputError

# --- jerklib.resources -----------------------------------------------------------------------


def test_check_memory_names_what_and_the_cap():
    resources.check_memory(resources.MEMORY_CAP, "fits")
    with pytest.raises(InputError, match=r"^population = 1e8 needs about 8 GiB; the cap is 4 GiB "
                                         r"\(jerklib.resources.MEMORY_CAP\)$"):
        resources.check_memory(8 * resources.GiB, "population = 1e8")


def test_check_memory_reads_the_cap_at_call_time(monkeypatch):
    monkeypatch.setattr(resources, "MEMORY_CAP", 16 * resources.GiB)
    resources.check_memory(8 * resources.GiB, "fits now")


def test_check_count_names_the_constant():
    assert resources.check_count("runs", resources.MAX_RUNS, "MAX_RUNS") == resources.MAX_RUNS
    with pytest.raises(InputError, match=r"^runs = 100000000 exceeds the cap of 100000 "
                                         r"\(jerklib.resources.MAX_RUNS\)$"):
        resources.check_count("runs", 100_000_000, "MAX_RUNS")


def test_optimizer_bytes_grows_with_every_factor():
    base = resources.optimizer_bytes(1, 30, 5, 100)
    for args in [(2, 30, 5, 100), (1, 60, 5, 100), (1, 30, 10, 100), (1, 30, 5, 200)]:
        assert resources.optimizer_bytes(*args) > base
    assert resources.optimizer_bytes(1, 10**8, 5, 100) > resources.MEMORY_CAP
