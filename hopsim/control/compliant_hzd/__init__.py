"""The compliant hybrid-zero-dynamics controller of Poulakakis (2009) ch. 6
on Thumper: :mod:`.slots` (what it reads and owns), :mod:`.outputs` (the
virtual constraints and the input–output linearisation (6.2)–(6.29)),
:mod:`.updates` (the subphase guards (6.32) and the inner-loop updates
(6.51)–(6.70)), :mod:`.controller` (the :class:`CompliantHZD` class),
:mod:`.samples` (the constraints along a run, as Figs. 6.7, 6.8 and 6.13
show them)."""

from .controller import CompliantHZD

__all__ = ["CompliantHZD"]
