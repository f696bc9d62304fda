"""A trained policy as one ONNX file, and that file run through onnxruntime.

The graph maps Table II's raw observation to the deterministic action in [-1, 1], with
VecNormalize's observation transform folded in:

    observation [batch, n] -> (x - mean) / sqrt(var + eps) -> clip(+-c)
        -> (Gemm -> Tanh) per hidden layer -> Gemm -> clip(-1, 1) -> action [batch, 10]

(a symmetric policy runs the layers on the mirror image too and averages, before the clip),

so the file alone is the policy. Its metadata holds what turns the action into servo
commands, ``q_cmd = clip(q_ref + w * span * action, lower, upper)`` (plain RL: about the zero
pose, with w = 1), and the scenario it was trained in (gait, control period, physics step), so
a robot-side runtime needs the file and the gait only. The graph is written node by node from
the safe policy files (``policy_files.Actor``, ``Normalizer``), not traced from torch, so the
export depends on no exporter's version.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from drake_ferl.config import Scenario
from drake_ferl.config_io import ConfigError, from_dict
from drake_ferl.policy_files import Actor, Normalizer, RunFolderError

if TYPE_CHECKING:
    from drake_ferl.mirror import SignedPermutation

OPSET = 17
IR_VERSION = 8  # onnxruntime 1.10 and later read it; newer IRs add nothing this graph uses
FORMAT = "drake_ferl.policy/1"
INPUT, OUTPUT = "observation", "action"


def policy_graph(actor: Actor, normalizer: Normalizer, metadata: dict[str, str],
                 mirror: tuple[SignedPermutation, SignedPermutation] | None = None):
    """The ONNX model (an ``onnx.ModelProto``) of ``normalizer`` then ``actor``. With the
    (observation, action) ``mirror`` of a symmetric policy, the actor runs on the normalised
    observation and on its mirror image, and the action is the mean of the first and the
    mirrored second (``drake_ferl.symmetric_policy``; its statistics are symmetric)."""
    import onnx
    from onnx import TensorProto, helper, numpy_helper

    def constant(name: str, value) -> onnx.TensorProto:
        return numpy_helper.from_array(np.asarray(value, dtype=np.float32), name)

    n_obs, n_act = actor.num_observations, actor.num_actions
    initializers, nodes = [], []
    x = INPUT
    if normalizer.enabled:
        std = np.sqrt(normalizer.var + normalizer.epsilon)
        initializers += [constant("obs_mean", normalizer.mean), constant("obs_std", std),
                         constant("obs_clip_low", -normalizer.clip),
                         constant("obs_clip_high", normalizer.clip)]
        nodes += [helper.make_node("Sub", [x, "obs_mean"], ["obs_centred"]),
                  helper.make_node("Div", ["obs_centred", "obs_std"], ["obs_scaled"]),
                  helper.make_node("Clip", ["obs_scaled", "obs_clip_low", "obs_clip_high"],
                                   ["obs_normalised"])]
        x = "obs_normalised"
    for i, (weight, bias) in enumerate(actor.layers):
        initializers += [constant(f"layer{i}_weight", weight), constant(f"layer{i}_bias", bias)]

    def network(x: str, prefix: str) -> str:
        for i in range(len(actor.layers)):
            out = f"{prefix}layer{i}_linear"
            nodes.append(helper.make_node("Gemm", [x, f"layer{i}_weight", f"layer{i}_bias"],
                                          [out], transB=1))
            if i < len(actor.layers) - 1:
                nodes.append(helper.make_node("Tanh", [out], [f"{prefix}layer{i}_tanh"]))
                x = f"{prefix}layer{i}_tanh"
            else:
                x = out
        return x

    def signed_permutation(x: str, name: str, mirror_map: SignedPermutation) -> str:
        initializers.extend([numpy_helper.from_array(mirror_map.source.astype(np.int64),
                                                     f"{name}_source"),
                             constant(f"{name}_sign", mirror_map.sign)])
        nodes.extend([helper.make_node("Gather", [x, f"{name}_source"], [f"{name}_gathered"],
                                       axis=1),
                      helper.make_node("Mul", [f"{name}_gathered", f"{name}_sign"], [name])])
        return name

    if mirror is None:
        x = network(x, "")
    else:
        own = network(x, "")
        other = network(signed_permutation(x, "obs_mirrored", mirror[0]), "mirror_")
        other = signed_permutation(other, "action_mirrored", mirror[1])
        initializers.append(constant("half", 0.5))
        nodes += [helper.make_node("Add", [own, other], ["action_sum"]),
                  helper.make_node("Mul", ["action_sum", "half"], ["action_mean"])]
        x = "action_mean"
    initializers += [constant("action_low", -1.0), constant("action_high", 1.0)]
    nodes.append(helper.make_node("Clip", [x, "action_low", "action_high"], [OUTPUT]))
    graph = helper.make_graph(
        nodes, "drake_ferl_policy",
        [helper.make_tensor_value_info(INPUT, TensorProto.FLOAT, ["batch", n_obs])],
        [helper.make_tensor_value_info(OUTPUT, TensorProto.FLOAT, ["batch", n_act])],
        initializers)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", OPSET)],
                              producer_name="drake_ferl")
    model.ir_version = IR_VERSION
    helper.set_model_props(model, {"format": FORMAT, **metadata})
    onnx.checker.check_model(model, full_check=True)
    return model


def policy_metadata(scenario: Scenario, *, span: np.ndarray, lower: np.ndarray,
                    upper: np.ndarray, joint_names: list[str], include_phase: bool,
                    source: str) -> dict[str, str]:
    """The file's metadata: every value a string (ONNX metadata is string to string)."""
    control = scenario.control
    variant = reference_variant(scenario)
    reference = {"paper": "q_ref(t)",
                 "stairs_plan": "q_ref(t) (the stairs plan: the feet follow the flight in "
                                "scenario.sim as a function of time)",
                 "capture_step": "q_ref(t, trunk velocity) (the capture-step variant: "
                                 "scenario.control.capture_step)",
                 "zmp_trunk_plan": "q_ref(t) (the trunk moved by the ZMP plan of "
                                   "drake_ferl.zmp_plan: gait.trunk_plan zmp)",
                 "cruise_swing": "q_ref(t) (the swing foot on the cruise profile of "
                                 "gait.swing_ramp)",
                 "zmp_trunk_plan+cruise_swing": "q_ref(t) (the trunk moved by the ZMP plan "
                                                "of drake_ferl.zmp_plan: gait.trunk_plan zmp; "
                                                "the swing foot on the cruise profile of "
                                                "gait.swing_ramp)"}[variant]
    return {
        "command": (f"q_cmd = clip({reference} + weight * span * action, joint_lower, "
                    "joint_upper)" if control.reference else
                    "q_cmd = clip(span * action, joint_lower, joint_upper) (plain RL: no "
                    "reference, weight 1, about the zero pose)"),
        "weight": repr(control.action_weight),
        "reference": json.dumps(bool(control.reference)),
        "reference_variant": variant,
        "joint_names": json.dumps(joint_names),
        "span_rad": json.dumps([float(s) for s in span]),
        "joint_lower_rad": json.dumps([float(v) for v in lower]),
        "joint_upper_rad": json.dumps([float(v) for v in upper]),
        "control_period_s": repr(float(scenario.sim.control_period)),
        "physics_step_s": repr(float(scenario.sim.time_step)),
        "include_phase": json.dumps(bool(include_phase)),
        "gait": json.dumps(dataclasses.asdict(scenario.gait)),
        "scenario": json.dumps(dataclasses.asdict(scenario), default=str),
        "source": source,
    }


def reference_variant(scenario: Scenario) -> str:
    """Which reference the policy corrects: "paper" (the paper's function of time), or one of
    the variants beyond it, "stairs_plan", "capture_step" (which also reads the trunk's
    velocity), or the gait's own variants "zmp_trunk_plan", "cruise_swing" or both joined by
    "+", so that a deployment knows what it must rebuild beside the network."""
    control = scenario.control
    if control.capture_step.enabled:
        return "capture_step"
    if control.stairs_plan.enabled:
        return "stairs_plan"
    gait = scenario.gait
    variants = [name for name, used in (("zmp_trunk_plan", gait.trunk_plan == "zmp"),
                                        ("cruise_swing", gait.swing_ramp is not None)) if used]
    return "+".join(variants) or "paper"


@dataclasses.dataclass
class OnnxPolicy:
    """An exported policy run by onnxruntime: call it on one raw observation (or a batch)."""

    path: Path
    session: object
    metadata: dict[str, str]
    num_observations: int
    num_actions: int

    @classmethod
    def load(cls, path: str | Path, num_observations: int | None = None,
             num_actions: int | None = None) -> OnnxPolicy:
        """Open ``path``; refuse a file that is not a drake_ferl policy of the given shape."""
        import onnxruntime as ort

        path = Path(path)
        if not path.is_file():
            raise RunFolderError(f"ONNX file {path} does not exist")
        options = ort.SessionOptions()
        options.intra_op_num_threads = options.inter_op_num_threads = 1
        try:
            session = ort.InferenceSession(str(path), options,
                                           providers=["CPUExecutionProvider"])
        except Exception as error:  # onnxruntime raises its own (Fail, InvalidGraph, ...)
            raise RunFolderError(f"ONNX file {path} is unreadable: {error}") from None
        (given,), (taken,) = session.get_inputs(), session.get_outputs()
        shapes = (given.shape, taken.shape)
        if len(given.shape) != 2 or len(taken.shape) != 2 or not all(
                isinstance(s[1], int) for s in shapes):
            raise RunFolderError(f"ONNX file {path}: input {given.shape} and output "
                                 f"{taken.shape} must be [batch, n]")
        metadata = dict(session.get_modelmeta().custom_metadata_map)
        policy = cls(path, session, metadata, given.shape[1], taken.shape[1])
        policy.require_shape(num_observations, num_actions)
        return policy

    def require_shape(self, num_observations: int | None, num_actions: int | None) -> None:
        """Refuse a file whose input or output size is not the robot's (None: any)."""
        for name, found, wanted in (("observations", self.num_observations, num_observations),
                                    ("actions", self.num_actions, num_actions)):
            if wanted is not None and found != wanted:
                raise RunFolderError(f"ONNX file {self.path} takes {self.num_observations} "
                                     f"observations and gives {self.num_actions} actions; "
                                     f"this robot has {wanted} {name}")

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        x = np.asarray(obs, dtype=np.float32)
        single = x.ndim == 1
        out = self.session.run(None, {self.session.get_inputs()[0].name:
                                      x[None] if single else x})[0]
        return np.asarray(out[0] if single else out, dtype=float)

    def scenario(self) -> Scenario:
        """The scenario the policy was trained in, from the file's metadata."""
        try:
            return from_dict(Scenario, json.loads(self.metadata["scenario"]), "scenario")
        except (KeyError, ValueError, ConfigError) as error:
            raise RunFolderError(f"ONNX file {self.path} has no usable scenario metadata "
                                 f"({error})") from None

    @property
    def act(self):
        """The policy as a function of one raw observation (as ``LoadedPolicy.act``)."""
        return self

    @property
    def include_phase(self) -> bool:
        return bool(json.loads(self.metadata.get("include_phase", "false")))
