"""TrunkCamera: Meshcat's camera follows the trunk, live and in a recorded replay."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import Value
from pydrake.math import RigidTransform
from pydrake.systems.framework import EventStatus, LeafSystem

CAMERA_PATH = "/Cameras/default"  # Meshcat's camera rig; its transform moves camera and target
# A 0.4 m robot is a speck from Meshcat's default camera: look at it from 0.95 m to its right,
# a little ahead of the trunk and above it.
CAMERA_IN_TRUNK = (0.15, -0.95, 0.35)  # m, from the trunk's ground point
TARGET_IN_TRUNK = (0.15, 0.0, 0.12)  # m


class TrunkCamera(LeafSystem):
    """Moves Meshcat's camera rig with the trunk's horizontal position.

    .. pydrake_system::

        name: TrunkCamera
        input_ports:
        - body_poses

    - ``body_poses``: the plant's ``body_poses`` output (List[RigidTransform], by body index).

    At every ``period`` it translates ``/Cameras/default`` to the trunk's (x, y); the camera
    keeps its height and its view direction. The transform also goes into the Meshcat
    recording, when one is being made, at the context's time, so a replay's camera follows the
    robot as the live view does. Meshcat's orbit controls act within the rig, so a user can
    still turn and zoom around the moving robot.
    """

    def __init__(self, meshcat, trunk_index, period: float) -> None:
        super().__init__()
        self._meshcat = meshcat
        self._trunk = int(trunk_index)
        self.body_poses_port = self.DeclareAbstractInputPort(
            "body_poses", Value([RigidTransform()]))
        self.DeclarePeriodicPublishEvent(period, 0.0, self._follow)
        self.DeclareInitializationPublishEvent(self._follow)
        meshcat.SetCameraPose(camera_in_world=list(CAMERA_IN_TRUNK),
                              target_in_world=list(TARGET_IN_TRUNK))

    def rig_pose(self, context) -> RigidTransform:
        """The camera rig's pose for this context: the trunk's horizontal translation."""
        X_WT = self.body_poses_port.Eval(context)[self._trunk]
        x, y, _ = X_WT.translation()
        return RigidTransform(np.array([x, y, 0.0]))

    def _follow(self, context) -> EventStatus:
        self._meshcat.SetTransform(CAMERA_PATH, self.rig_pose(context),
                                   time_in_recording=context.get_time())
        return EventStatus.Succeeded()
