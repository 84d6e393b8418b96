"""The backend protocol: how the action-perception loop drives an arm (thesis Fig. 3.11 c).

The loop (:mod:`secplan.robot.loop`) needs five calls. The kinematic cell and the pybullet
cell implement them; a real KUKA LBR attaches by implementing them over its control stack:

``perceive() -> Scene``
    Look at the table and return the scene in the planner's format (SEM, positions, sizes,
    ESEC free directions). Called only while the hand holds nothing. On a real cell: grab
    RGB-D frames, segment and track objects, build per-object clouds and call
    :func:`secplan.geometry.perceive`. Slow (the thesis: relative poses "should not be
    computed for every frame"), so the loop calls it once per action.

``observe() -> networkx.Graph``
    One keyframe of the observed SEC: the touching graph as tracked *now*, plus a node
    ``"hand"`` with edges to what the hand touches. Called after every movement primitive.
    On a real cell the hand row comes from the gripper's state and the wrist force/torque
    reading (the FRI reports the external torques at 1 kHz; "the robot knows when it
    touches"), the object rows from the tracker.

``execute(primitive: PrimitiveCall) -> None``
    Run one movement primitive to completion and return. Blocking: when it returns the arm
    is at rest. On a real LBR the backend turns the primitive into a Cartesian target (from
    the object's pose and approach direction), a joint trajectory (IK with limits, ruckig
    time parameterisation, :mod:`secplan.robot.trajectory`) and streams it: through the FRI
    (Fast Robot Interface, position commands every 1-5 ms from a real-time thread, the
    backend waits until the last set-point is reached and the commanded-minus-measured error
    is small), or through ROS ``ros2_control`` as a ``FollowJointTrajectory`` action goal
    whose result ends the call. Raises :class:`Unreachable` for targets outside the
    workspace or joint limits (before moving), :class:`ExecutionError` when the arm stops
    (safety stop, controller error, a grasp that closed on nothing).

``recover() -> None``
    After a failed action: put down whatever the hand holds where it was taken from and go
    home, so that the scene can be perceived and replanned.

``snapshot() -> numpy.ndarray``
    An RGB image of the cell for ``--record`` (H x W x 3, uint8).

No class here pretends to talk to hardware: a real-arm backend belongs with its driver.

Fault injection (``secplan run --inject``) is a second, optional protocol,
:class:`FaultInjection`: four calls through which :mod:`secplan.robot.faults` makes things
go wrong, so that the faults never touch a backend's internals. The kinematic and the
pybullet cell offer it; a real-arm backend need not (``--inject`` then stops with a
one-line error before anything moves).
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import networkx as nx
import numpy as np


class ExecutionError(RuntimeError):
    """The arm could not carry out a primitive (reason in the message)."""


class Unreachable(ExecutionError):
    """A target lies outside the arm's workspace or joint limits; nothing was moved."""


@runtime_checkable
class Backend(Protocol):
    """What the loop needs from an arm and its camera; see the module docstring."""

    name: str

    def perceive(self): ...

    def observe(self) -> nx.Graph: ...

    def execute(self, primitive) -> None: ...

    def recover(self) -> None: ...

    def snapshot(self) -> np.ndarray: ...


@runtime_checkable
class FaultInjection(Protocol):
    """What a backend offers so that :mod:`secplan.robot.faults` can make things go wrong.

    Each call changes the cell's world (or what its camera reports) the way a real fault
    would; none moves the arm. Object names are the scene's.
    """

    def slip_on_next_transport(self, obj: str) -> None:
        """``obj`` slips from the gripper half way through its next transport."""
        ...

    def hide_in(self, obj: str, parent: str) -> None:
        """From now on the camera reports ``obj`` as part of ``parent`` (a missed cut piece)."""
        ...

    def move_out_of_reach(self, obj: str) -> None:
        """Put ``obj``, with what stands on it, beyond the arm's reach (before the run)."""
        ...

    def external_push(self, obj: str) -> str:
        """Someone pushes ``obj`` along its support; returns a log line saying what happened."""
        ...
