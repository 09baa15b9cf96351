"""``learners.protocols.resolve_protocol``: the default follows a fixed count; contradictions fail."""

import pytest

from learners.errors import InputError
from learners.protocols import resolve_protocol

WORDS = {"goal": "every start works", "fixed_by": "--episodes", "thesis_count": "100 episodes"}


def test_protocols__default_is_validated_unless_the_count_is_fixed():
    assert resolve_protocol(None, False, None, **WORDS) == "validated"
    assert resolve_protocol(None, True, None, **WORDS) == "thesis"
    assert resolve_protocol("thesis", False, None, **WORDS) == "thesis"


@pytest.mark.parametrize(("protocol", "fixed", "budget", "message"), [
    ("fixed", False, None, "--protocol: must be one of validated, thesis, got 'fixed'"),
    ("validated", True, None, "--protocol validated learns in rounds until every start works or --budget "
                              "episodes have run: drop --episodes, or use --protocol thesis"),
    ("thesis", False, 50, "--budget: only with --protocol validated (the thesis protocol learns 100 "
                          "episodes; set them with --episodes)"),
])
def test_protocols__contradictions_name_the_option(protocol, fixed, budget, message):
    with pytest.raises(InputError) as error:
        resolve_protocol(protocol, fixed, budget, **WORDS)
    assert str(error.value) == message
