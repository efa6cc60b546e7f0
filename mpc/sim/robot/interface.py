"""Simulation stage: the small robot interface that hands and sensors depend on (not `Robot`)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np

Pose = tuple[np.ndarray, np.ndarray]


class Clock(Protocol):
    """The simulation clock (a `World` is one): physics ticks of `dt` seconds."""

    @property
    def tick(self) -> int:
        """Physics ticks since the world was built."""
        ...

    @property
    def dt(self) -> float:
        """Seconds per physics tick."""
        ...

    @property
    def time(self) -> float:
        """Simulated seconds since the world was built."""
        ...

    def add_post_step(self, hook: Callable[[], None]) -> None:
        """Call `hook` after every physics step (a hand's firmware runs there)."""
        ...


class RobotModel(Protocol):
    """What a hand or a sensor may use of the robot it is mounted on (`Robot` implements it).

    Indices are pybullet's: a joint's index is also its child link's; the DOF vector lists the
    movable joints in index order (`dof` maps joint indices into it)."""

    client: Any                       # the BulletClient API
    id: int                           # the robot's pybullet body
    name: str
    model_key: str                    # the loaded model and its placement: equal keys, equal
                                      # kinematics (hands cache what they derive from it)
    clock: Clock
    tool_link: int                    # the link the tool frame is fixed to (its pose: tool_pose)
    joint_efforts: np.ndarray         # N or N m per DOF (URDF effort limits)
    joint_velocity_limits: np.ndarray  # m/s or rad/s per DOF (URDF velocity limits)
    mimics: list[dict[str, Any]]      # the URDF's <mimic> joints: {joint, follows, ratio, offset}

    def joint_index(self, name: str) -> int:
        """Joint index by URDF name (KeyError if the model has none)."""
        ...

    def link_index(self, name: str) -> int:
        """Link index by URDF name, -1 for the base link (KeyError if the model has none)."""
        ...

    def dof(self, joints: Sequence[int]) -> np.ndarray:
        """Positions of the given joint indices within the DOF vector."""
        ...

    @property
    def q_all(self) -> np.ndarray:
        """Joint positions of every DOF this tick (m or rad)."""
        ...

    @property
    def qd_all(self) -> np.ndarray:
        """Joint velocities of every DOF this tick (m/s or rad/s)."""
        ...

    def invalidate(self) -> None:
        """Forget cached joint readings (after resetJointState during setup)."""
        ...

    def reaction(self) -> tuple[float, ...]:
        """The wrist sensor joint's reaction wrench of the last step (raw pybullet order)."""
        ...

    def contacts(self) -> tuple[Any, ...]:
        """The last step's contact points with the robot as body A (getContactPoints)."""
        ...

    def contacts_by_link(self) -> dict[int, list[Any]]:
        """`contacts` by the robot's link index, each in pybullet's order."""
        ...

    def tool_pose(self) -> Pose:
        """Tool frame position and quaternion [x, y, z, w] in the task frame."""
        ...

    def tool_rotation(self) -> np.ndarray:
        """The tool frame's axes as a 3x3 matrix (columns, task frame; read-only), this tick."""
        ...

    def link_state(self, link: int) -> tuple[Any, ...]:
        """`getLinkState(link, computeForwardKinematics=1)` of this tick."""
        ...

    def link_states(self, links: Sequence[int]) -> list[tuple[Any, ...]]:
        """`link_state` of several links (one forward-kinematics pass)."""
        ...

    def pad_forces(self) -> dict[str, float]:
        """Filtered normal force (N) on each tactile pad, by link name ({} without pads)."""
        ...

    def pad_force_vectors(self) -> dict[str, np.ndarray]:
        """The same forces as vectors (world frame, N, the force on the pad), by link name."""
        ...
