"""Snapshot strips of a gait, like the paper's Figure 5, rendered headless by Drake's VTK.

A strip is a row of frames of the robot seen from its right side, each frame centred on the
trunk at that moment (the robot walks to the right of the picture). The poses come from a
``GaitRecording`` (its plant positions), so the pictures show exactly the rollout the
metrics were computed from.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from drake_ferl.config import SimConfig
from drake_ferl.figures import FIGURE_DPI, save_png
from drake_ferl.robot import TRUNK_BODY, add_robot
from drake_ferl.terrain import add_terrain

FRAME_SIZE = (220, 300)  # px, width x height of one frame
FIELD_OF_VIEW = np.radians(40.0)  # vertical
CAMERA_DISTANCE = 0.75  # m, from the trunk, on its right (-y)
CAMERA_HEIGHT = 0.20  # m above the ground
LOOK_AT_HEIGHT = 0.13  # m


def _load_triton_before_vtk() -> None:
    """Load torch's compiler stack (and with it Triton's bundled LLVM) before VTK renders.

    Drake's headless VTK brings its own LLVM (through Mesa). Once it has rendered, loading
    Triton's LLVM segfaults the process, and torch loads Triton as soon as SB3 builds an Adam
    optimiser (``PPO.load``). In the opposite order both work. So a process that renders a
    strip of the reference alone and then loads a policy would crash; loading Triton first
    here prevents it (about a second, once per process)."""
    import torch._dynamo  # noqa: F401


class SnapshotRenderer:
    """A plant with the robot and the terrain, and a VTK camera that can be placed anywhere."""

    def __init__(self, sim: SimConfig) -> None:
        _load_triton_before_vtk()
        from pydrake.geometry import (
            ClippingRange,
            ColorRenderCamera,
            LightParameter,
            MakeRenderEngineVtk,
            RenderCameraCore,
            RenderEngineVtkParams,
        )
        from pydrake.math import RigidTransform
        from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
        from pydrake.systems.framework import DiagramBuilder
        from pydrake.systems.sensors import CameraInfo

        builder = DiagramBuilder()
        self.plant, self.scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        # A sun from above and a weaker head light: the default head light alone leaves the
        # ground, seen at a grazing angle, black.
        lights = [LightParameter(type="directional", frame="world", direction=[0.3, 0.6, -1.0],
                                 intensity=1.0),
                  LightParameter(type="directional", frame="camera", direction=[0.0, 0.0, 1.0],
                                 intensity=0.5)]
        params = RenderEngineVtkParams(lights=lights, default_clear_color=[0.93, 0.95, 1.0])
        self.scene_graph.AddRenderer("vtk", MakeRenderEngineVtk(params))
        add_robot(self.plant, sim.sdf_path)
        add_terrain(self.plant, sim)
        self.plant.Finalize()
        # The trunk is the floating base: [quaternion (4), position (3)] from this index.
        self._trunk_x = self.plant.GetBodyByName(TRUNK_BODY).floating_positions_start() + 4
        self.diagram = builder.Build()
        self.context = self.diagram.CreateDefaultContext()
        width, height = FRAME_SIZE
        core = RenderCameraCore("vtk", CameraInfo(width, height, FIELD_OF_VIEW),
                                ClippingRange(0.01, 20.0), RigidTransform())
        self.camera = ColorRenderCamera(core, False)

    def render(self, positions: np.ndarray) -> np.ndarray:
        """An RGB image (H, W, 3) of the plant at generalized ``positions``, from the right."""
        from pydrake.math import RigidTransform, RotationMatrix

        plant_context = self.plant.GetMyMutableContextFromRoot(self.context)
        self.plant.SetPositions(plant_context, positions)
        x = float(positions[self._trunk_x])
        eye = np.array([x, -CAMERA_DISTANCE, CAMERA_HEIGHT])
        forward = np.array([x, 0.0, LOOK_AT_HEIGHT]) - eye
        forward /= np.linalg.norm(forward)
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        # Camera frame: +z looks forward, +x is the image's right, +y its down.
        X_WC = RigidTransform(RotationMatrix(np.column_stack([right, down, forward])), eye)
        sg_context = self.scene_graph.GetMyContextFromRoot(self.context)
        query = self.scene_graph.get_query_output_port().Eval(sg_context)
        image = query.RenderColorImage(self.camera, self.scene_graph.world_frame_id(), X_WC)
        return np.array(image.data)[:, :, :3].copy()


def render_strip(sim: SimConfig, positions: Sequence[np.ndarray], times: Sequence[float],
                 path: Path, title: str | None = None) -> None:
    """Write a PNG strip: one frame per pose, labelled with its time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    renderer = SnapshotRenderer(sim)
    frames = [renderer.render(p) for p in positions]
    width, height = FRAME_SIZE  # the strip is sized in inches at the figures' dpi, so that
    inch = FIGURE_DPI  # each frame keeps its rendered pixels
    fig, axes = plt.subplots(1, len(frames),
                             figsize=(len(frames) * width / inch, height / inch + 0.5),
                             squeeze=False)
    for ax, frame, t in zip(axes[0], frames, times, strict=True):
        ax.imshow(frame)
        ax.set_title(f"{t:.2f} s", fontsize=9)
        ax.axis("off")
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    save_png(fig, path)
