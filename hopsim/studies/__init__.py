"""Model-specific studies: the theses' experiments on one model, a floor above
the generic analysis (which knows only a system and a section) and the models.

* :mod:`.slip_basin` – auto-stabilisation of the SLIP, S §4.1.3, Fig. 17–18;
* :mod:`.slip_surface` – the SLIP's surface of gaits, S Fig. 18 and 31;
* :mod:`.monopod_passive_gaits` – passive gaits of the monopod, S §5.3.1;
* :mod:`.starts` – starting states a scenario's ``[start]`` may name that a
  study computes (e.g. the monopod's exact passive gait).

The package imports none of them, so that naming one loads only its own.
"""
