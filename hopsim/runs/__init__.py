"""Scenario kinds, one module each, and their registry :data:`KINDS`.

A kind (:class:`~.kind.Kind`) says how a scenario of that ``kind`` is checked
when it loads, run into its report folder and shown on the command line;
:mod:`.summary` holds what every kind writes. A new kind is one module here
(with its ``KIND``), one entry below and its scenario files.
"""

from . import (
    aslip_transients,
    basin,
    comparison,
    control,
    event_lqr,
    family,
    gaits,
    passive_gaits,
    simulate,
    thumper_hzd,
)
from .kind import Kind
from .summary import Report

KINDS: dict[str, Kind] = {
    k.name: k
    for k in (
        simulate.KIND,
        gaits.KIND,
        control.KIND,
        family.KIND,
        basin.KIND,
        passive_gaits.KIND,
        comparison.KIND,
        event_lqr.KIND,
        aslip_transients.KIND,
        thumper_hzd.KIND,
    )
}

__all__ = ["KINDS", "Kind", "Report"]
