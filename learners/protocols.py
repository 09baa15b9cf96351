"""The two learning protocols (issue 16): validation-aware rounds, or the thesis's fixed episode counts."""

from __future__ import annotations

from learners.errors import InputError

PROTOCOLS = ("validated", "thesis")


def resolve_protocol(protocol: str | None, fixed: bool, budget: int | None, *, goal: str, fixed_by: str,
                     thesis_count: str) -> str:
    """The protocol: ``protocol``, else ``thesis`` when the count is ``fixed``, else ``validated``.

    ``goal`` says when validated learning stops (``every feasible start finishes``), ``fixed_by``
    what fixes the count (``--episodes``), ``thesis_count`` how many episodes the thesis learns.

    Raises:
        InputError: an unknown protocol, ``validated`` with a fixed count, or ``--budget`` with ``thesis``.
    """
    if protocol is None:
        protocol = "thesis" if fixed else "validated"
    if protocol not in PROTOCOLS:
        raise InputError(f"--protocol: must be one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    if protocol == "validated" and fixed:
        raise InputError(f"--protocol validated learns in rounds until {goal} or --budget episodes have run: "
                         f"drop {fixed_by}, or use --protocol thesis")
    if protocol == "thesis" and budget is not None:
        raise InputError(f"--budget: only with --protocol validated (the thesis protocol learns "
                         f"{thesis_count}; set them with --episodes)")
    return protocol
