"""Synchronous stepping (ssl-simulation-protocol's draft ``SimulationSyncRequest``): the client moves the clock.

Pure like ``sim.simproto``: no socket and no clock (``sim.sync_server`` owns the TCP side), so every request a
client could send is a unit test. :meth:`SyncStepper.handle` takes one serialized request and returns the
serialized ``SimulationSyncResponse``; in this order it

1. applies the ``simulator_command`` (teleports; ``sim.simproto_control``, as on port 10300),
2. applies the ``robot_control`` to the team the stepper serves (``sim.simproto``, as on 10301/10302: the sync
   request names no team, so the server is started for one, ``--sync-team``),
3. advances the field by ``sim_step`` in whole physics steps: the stepper keeps the sum of every ``sim_step``
   asked for and steps the world to the physics step nearest that sum, so a step that is not a multiple of the
   physics step (1/60 s at 500 Hz) never drifts: the world is within half a physics step of the time asked for.
   It steps in chunks of at most one control period, the game controller judging after each, as the
   free-running field does;
4. answers with one ``SSL_DetectionFrame`` per camera of the field after the step
   (:meth:`sim.camera.CameraSystem.snapshot`: the profile's noise and drops from the seeded generator, no
   rates and no latency) and one ``RobotFeedback`` per robot of the team on the field, in id order.

Every ``SimulatorError`` (of the command, of the robot control, of the request itself) goes into the response's
``robot_control_response.errors``: the draft's response has no other place for them. A request that does not
parse, has fields the schema does not know (another message sent on this port, most likely), or asks for a
``sim_step`` that is not finite, is negative or is over :data:`MAX_SIM_STEP` is refused as a whole: nothing is
applied, the world does not move, the response carries the one error and no detection. A missing ``sim_step``
is 0: the commands are applied and the field is seen as it is. ``simulation_speed`` has no meaning when the
client steps; it is refused (``UNSUPPORTED_IN_SYNC``) and the rest of the command applies.

No wall clock anywhere: the same requests to a field built from the same options give the same bytes.
"""

from __future__ import annotations

import math
from collections import Counter

from google.protobuf import unknown_fields

from robostack.model.world import TeamColor
from robostack.proto import parse
from robostack.proto.ssl_simulation_control_pb2 import SimulatorResponse
from robostack.proto.ssl_simulation_error_pb2 import SimulatorError
from robostack.proto.ssl_simulation_robot_feedback_pb2 import RobotControlResponse
from robostack.proto.ssl_simulation_synchronous_pb2 import SimulationSyncRequest, SimulationSyncResponse
from robostack.vision.codec import detection_to_proto
from sim.runner import SimulatedField
from sim.simproto import DEFAULT_LIMITS, ControlLimits, apply_robot_control, apply_simulator_command
from sim.simproto_errors import ErrorCode, SimulationDecodeError, refuse

MAX_SIM_STEP = 10.0
"""Seconds one request may ask for: 5000 physics steps at 500 Hz, about a second of CPU on a full field."""


class SyncStepper:
    """The field stepped by one client's requests, for the robots of ``team``; see the module docstring."""

    def __init__(
        self, field: SimulatedField, team: TeamColor, *, limits: ControlLimits = DEFAULT_LIMITS
    ) -> None:
        if team not in (TeamColor.YELLOW, TeamColor.BLUE):
            raise ValueError(f"team: expected YELLOW or BLUE, got {team!r}")
        self.field = field
        self.team = team
        self.limits = limits
        self.counts: Counter[str] = Counter()  # refusals by SimulatorError code, and "requests"
        self._asked = field.world.time  # the sum of every sim_step asked for, s
        self._referee: list[bytes] = []

    def take_referee(self) -> list[bytes]:
        """The Referee datagrams the game controller sent during the steps since the last call, oldest first."""
        out, self._referee = self._referee, []
        return out

    def handle(self, payload: bytes) -> bytes:
        """Apply one serialized ``SimulationSyncRequest``; returns the serialized ``SimulationSyncResponse``."""
        self.counts["requests"] += 1
        errors: list[SimulatorError] = []
        response = SimulationSyncResponse()
        request = self._request(payload, errors)
        if request is not None:
            world = self.field.world
            if request.HasField("simulator_command"):
                self._command(request, errors)
            if request.HasField("robot_control"):
                wire = request.robot_control.SerializePartialToString()
                answer = apply_robot_control(world, self.team, wire, limits=self.limits, counts=self.counts)
                errors.extend(RobotControlResponse.FromString(answer).errors)
            self._step(request.sim_step)
            for frame in self.field.cameras.snapshot(world.truth()):
                detection_to_proto(frame, response.detection.add())
            feedback = response.robot_control_response.feedback
            for color, robot_id in world.robot_keys:
                if color is self.team:
                    feedback.add(id=robot_id, dribbler_ball_contact=world.ball_at_bar(color, robot_id))
        response.robot_control_response.errors.extend(errors)
        return response.SerializeToString()

    def _request(self, payload: bytes, errors: list[SimulatorError]) -> SimulationSyncRequest | None:
        """The request, or ``None`` (refused whole, the error added) when it must not be applied."""
        try:
            request = parse(
                SimulationSyncRequest(),
                payload,
                SimulationDecodeError,
                allow_empty=True,
                check_required=False,
            )
        except SimulationDecodeError as error:
            refuse(
                errors, self.counts, ErrorCode.DECODE_FAILED, f"not a SimulationSyncRequest: {error.detail}"
            )
            return None
        if len(unknown_fields.UnknownFieldSet(request)):
            refuse(
                errors,
                self.counts,
                ErrorCode.WRONG_MESSAGE,
                "fields a SimulationSyncRequest does not have: another message type?",
            )
            return None
        step = request.sim_step
        if not (math.isfinite(step) and 0.0 <= step <= MAX_SIM_STEP):
            refuse(
                errors,
                self.counts,
                ErrorCode.BAD_SIM_STEP,
                f"sim_step {step} s is not in [0, {MAX_SIM_STEP}]",
            )
            return None
        return request

    def _command(self, request: SimulationSyncRequest, errors: list[SimulatorError]) -> None:
        wire = request.simulator_command.SerializePartialToString()
        outcome = apply_simulator_command(self.field.world, wire, counts=self.counts)
        errors.extend(SimulatorResponse.FromString(outcome.response).errors)
        if outcome.simulation_speed is not None:
            refuse(
                errors,
                self.counts,
                ErrorCode.UNSUPPORTED_IN_SYNC,
                "simulation_speed: the client steps the simulation here",
            )

    def _step(self, sim_step: float) -> None:
        """Advance to the physics step nearest the sum asked for, the game controller judging every control
        period (and at the end of the step)."""
        field, world = self.field, self.field.world
        self._asked += float(sim_step)
        target = round(self._asked * world.physics_hz)
        per_tick = round(world.physics_hz * field.dt)
        while world.steps < target:
            boundary = (world.steps // per_tick + 1) * per_tick
            world.step_to(min(target, boundary) / world.physics_hz)
            field.truth = world.truth()
            field.game_controller.tick(world)
            self._referee += field.game_controller.due(world.time)
