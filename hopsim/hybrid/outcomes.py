"""How a simulation ended: a value with a reason, never an exception.

Physics outcomes (the robot fell, never touched down, chattered, pulled on the
ground) are results a researcher wants to see; exceptions are kept for misuse.
Each status carries a default message that says what happened and what to try.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum


class Status(IntEnum):
    """Integer codes shared by the compiled kernel and the Python engine."""

    COMPLETED = 0  # reached the final time, the event budget or the stop event
    FELL = 1  # a fall guard fired (COM below ground, leg beyond ±π/2, ...)
    NO_TOUCHDOWN = 2  # a flight phase lasted longer than its allowed duration
    CHATTERING = 3  # too many events in a short interval (Zeno behaviour)
    CONTACT_LOST = 4  # normal ground force became negative during stance
    STEP_FAILED = 5  # the integrator could not keep the error below tolerance
    STEP_LIMIT = 6  # a phase needed more integrator steps than allowed
    BUFFER_FULL = 7  # internal: sample buffer exhausted (engine enlarges it)
    STUCK = 8  # a stance phase lasted longer than its allowed duration
    NO_RETURN = 9  # a return map ended before the flow came back to its section
    NON_FINITE = 10  # the state became NaN or infinite (the engine stops at once)
    SLIPPED = 11  # the ground force left the friction cone during stance


REMEDY = {
    Status.COMPLETED: "the run ended as requested",
    Status.FELL: "the model fell; start closer to a periodic gait or add a controller",
    Status.NO_TOUCHDOWN: "no touchdown within the allowed flight time; check the "
    "initial height and velocity or raise max_phase_duration",
    Status.CHATTERING: "the phases would switch without end (Zeno behaviour), e.g. a "
    "false landing where the ground would have to pull the foot (S eq. (19)); saturate "
    "the force law (S eq. (20)) or keep a force margin (22), or check the guards for "
    "normal phase switching",
    Status.CONTACT_LOST: "the leg would have to pull on the ground; reduce the "
    "actuation or let the foot lift off",
    Status.STEP_FAILED: "the integrator step fell below its minimum; the dynamics "
    "may be singular here (leg length near zero?)",
    Status.STEP_LIMIT: "a phase needed too many steps; loosen rtol/atol or raise max_steps",
    Status.BUFFER_FULL: "sample buffer exhausted",
    Status.NO_RETURN: "the flow did not come back to the section in time; pick a "
    "section the orbit crosses every stride or raise the time limit",
    Status.NON_FINITE: "the state became NaN or infinite; the start or the parameters "
    "lie outside the range where the model's equations hold: give finite values of "
    "plausible size",
    Status.SLIPPED: "the ground force left the friction cone |F_T| <= mu F_N (the toe "
    "would slip); land with a steeper leg, reduce the actuation or raise mu",
    Status.STUCK: "no lift-off within the allowed stance time; check the leg stiffness "
    "and the touchdown state",
}


@dataclass(frozen=True)
class Outcome:
    """Status of a run plus a human-readable reason.

    ``reason`` names the guard or rule that ended the run (e.g. "fell: COM below
    ground at t = 1.23 s") and the remedy to try.
    """

    status: Status
    reason: str

    @property
    def ok(self) -> bool:
        return self.status == Status.COMPLETED

    def to_dict(self) -> dict[str, str]:
        return {"status": self.status.name.lower(), "reason": self.reason}
