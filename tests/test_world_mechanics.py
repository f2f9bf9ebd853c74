"""The manipulation worlds' mechanics, each simulated on its model alone:
the door's latch holds it shut until the handle is pressed past its unlatch
angle, the handle springs back when let go; the surprise lever needs a pull
past 45 degrees against its spring and returns when let go."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.systems.analysis import Simulator
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.common.value import AbstractValue
from pydrake.multibody.math import SpatialForce
from pydrake.multibody.plant import ExternallyAppliedSpatialForce
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.primitives import Adder, ConstantVectorSource

from drake_director.config.scenario import load_scenario, make_package_map
from drake_director.config.typed_yaml import ConfigError
from drake_director.config.mechanism_settings import Latch, MechanismSettings
from drake_director.core.affordances import make_affordance
from drake_director.experiments.surprise_scenarios import plug_truth
from drake_director.sim.mechanisms import Mechanisms, latched

PUSH = 40.0
"""N m on the hinge, opening: a firm push of about 50 N near the handle."""


def _world(model: str, fixed: str, torques: dict[str, float], latch: Latch | None = None):
    """A plant of ``model`` (models/world/MODEL.sdf) with its frame ``fixed``
    welded to the world, constant joint torques, and the latch if given."""
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.001), builder)
    parser = Parser(plant)
    parser.package_map().AddMap(make_package_map())
    parser.AddModels(url=f"package://drake_director_models/world/{model}.sdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(fixed))
    plant.Finalize()
    tau = np.zeros(plant.num_velocities())
    for joint, torque in torques.items():
        tau[plant.GetJointByName(joint).velocity_start()] = torque
    sources = [builder.AddSystem(ConstantVectorSource(tau)).get_output_port()]
    if latch is not None:
        mechanisms = builder.AddSystem(Mechanisms(plant, MechanismSettings(latches=[latch])))
        builder.Connect(plant.get_state_output_port(), mechanisms.get_input_port())
        sources.append(mechanisms.get_output_port())
    adder = builder.AddSystem(Adder(len(sources), plant.num_velocities()))
    for k, port in enumerate(sources):
        builder.Connect(port, adder.get_input_port(k))
    builder.Connect(adder.get_output_port(), plant.get_applied_generalized_force_input_port())
    simulator = Simulator(builder.Build())
    return simulator, plant, plant.GetMyContextFromRoot(simulator.get_mutable_context())


def _door(push: float, handle_torque: float, latch: Latch | None = Latch()):
    # The door opens toward negative hinge angles.
    simulator, plant, context = _world("door", "door_frame", {"hinge": -push, "handle_joint": handle_torque}, latch)
    hinge, handle = plant.GetJointByName("hinge"), plant.GetJointByName("handle_joint")

    def angles():
        return math.degrees(-hinge.get_angle(context)), math.degrees(handle.get_angle(context))
    return simulator, angles


def test_a_latched_door_does_not_open_under_a_push():
    simulator, angles = _door(PUSH, 0.0)
    simulator.AdvanceTo(2.0)
    opened, handle = angles()
    assert opened < 1.5  # within the bolt's throw: shut
    assert handle < 1.0  # the handle at rest (its return spring holds it against its stop)


def test_without_the_latch_the_same_push_swings_it_open():
    simulator, angles = _door(PUSH, 0.0, latch=None)
    simulator.AdvanceTo(2.0)
    assert angles()[0] > 45.0


def test_the_handle_pressed_past_the_unlatch_angle_lets_the_door_open():
    # 3 N m on the handle: past 45 degrees against its return spring, to its stop.
    simulator, angles = _door(PUSH, 3.0)
    simulator.AdvanceTo(2.0)
    opened, handle = angles()
    assert handle > 45.0
    assert opened > 45.0


def test_a_handle_turned_short_of_the_unlatch_angle_leaves_the_door_shut():
    # 1.0 N m holds the lever about 20 degrees down: not enough to draw the bolt.
    simulator, angles = _door(PUSH, 1.0)
    simulator.AdvanceTo(2.0)
    opened, handle = angles()
    assert 5.0 < handle < 45.0
    assert opened < 1.5


def test_the_handle_springs_back_when_let_go():
    simulator, angles = _door(0.0, 0.0)
    context = simulator.get_mutable_context()
    plant = simulator.get_system().GetSubsystemByName("plant")
    plant.GetJointByName("handle_joint").set_angle(plant.GetMyMutableContextFromRoot(context), math.radians(60))
    simulator.AdvanceTo(1.0)
    assert angles()[1] < 1.0


def test_a_door_swung_shut_with_the_handle_up_latches_again():
    simulator, angles = _door(0.0, 0.0)
    context = simulator.get_mutable_context()
    plant = simulator.get_system().GetSubsystemByName("plant")
    hinge = plant.GetJointByName("hinge")
    plant_context = plant.GetMyMutableContextFromRoot(context)
    hinge.set_angle(plant_context, math.radians(-0.5))  # nearly shut, the handle up: the bolt catches it
    assert latched(Latch(), hinge.get_angle(plant_context), 0.0)
    hinge.set_angular_rate(plant_context, -0.5)  # and it is swinging open
    simulator.AdvanceTo(1.0)
    assert angles()[0] < 1.5
    hinge.set_angle(plant_context, math.radians(-20.0))  # well open: the bolt is past the strike
    assert not latched(Latch(), hinge.get_angle(plant_context), 0.0)


def test_the_door_scenario_lists_its_latch_and_bad_latches_are_refused(tmp_path):
    scenario = load_scenario("door")
    (latch,) = scenario.mechanisms.latches
    assert (latch.model, latch.hinge, latch.handle, latch.unlatch_deg) == ("door", "hinge", "handle_joint", 45.0)
    bad = tmp_path / "bad.scenario.yaml"
    bad.write_text("include: atlas_on_ground\nname: bad\nmechanisms:\n  latches:\n    - {model: door, unlatch_deg: 120}"
                   "\ndirectives: []\n")
    with pytest.raises(ConfigError, match=r"mechanisms\.latches\[0\]\.unlatch_deg.*outside \(0, 90\)"):
        load_scenario(bad)


def _lever(pull: float):
    simulator, plant, context = _world("lever", "panel", {"lever_joint": pull})
    return simulator, lambda: math.degrees(plant.GetJointByName("lever_joint").get_angle(context))


def test_the_lever_rests_up_and_a_light_pull_does_not_take_it_past_45_degrees():
    simulator, pulled = _lever(0.0)
    simulator.AdvanceTo(1.0)
    assert pulled() < 0.5  # its spring holds it against its stop, its own weight notwithstanding
    simulator, pulled = _lever(3.0)  # 12 N at the grasp
    simulator.AdvanceTo(2.0)
    assert 5.0 < pulled() < 45.0


def test_a_firm_pull_takes_the_lever_past_45_degrees_and_it_springs_back_when_let_go():
    simulator, pulled = _lever(6.0)  # 25 N at the grasp
    simulator.AdvanceTo(2.0)
    assert pulled() > 45.0
    simulator, pulled = _lever(0.0)
    plant = simulator.get_system().GetSubsystemByName("plant")
    plant.GetJointByName("lever_joint").set_angle(plant.GetMyMutableContextFromRoot(simulator.get_mutable_context()),
                                                  math.radians(70.0))
    simulator.AdvanceTo(1.5)
    assert pulled() < 1.0


def test_the_surprise_lever_scenario_has_randomized_trials():
    a, b = load_scenario("surprise_lever", trial=1), load_scenario("surprise_lever", trial=2)
    assert a.description != b.description and "surprise_lever trial 1" in a.description
    assert load_scenario("surprise_lever", trial=1).description == a.description  # the same seed, the same world


def test_the_door_scenarios_sim_holds_its_door_with_the_latch():
    """The sim builder adds the scenario's latch: the door in the robot's world
    does not swing open when sent swinging, until its handle is down."""
    from drake_director.sim.builder import build_sim

    sim = build_sim(load_scenario("door", base="harnessed"), None, sensors=False)
    assert sim.diagram.HasSubsystemNamed("mechanisms")
    simulator = Simulator(sim.diagram)
    context = sim.plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    hinge = sim.plant.GetJointByName("hinge")
    hinge.set_angular_rate(context, -1.0)  # swinging open at 1 rad/s
    simulator.AdvanceTo(0.3)
    assert math.degrees(-hinge.get_angle(context)) < 1.5


# -- the plug and its sockets --------------------------------------------------------------
class _HeldPlug(LeafSystem):
    """A hand holding the plug compliantly (a stiff spring-damper to a target
    pose, its weight borne) and carrying it along a straight line: from 6 cm
    before the line's end (the tip 1 cm out of the mouth) at 3 cm/s to 15 mm
    past it (so it pushes, 6 N, once there)."""

    def __init__(self, plant, X_W_end: RigidTransform):
        super().__init__()
        self._plant, self._context = plant, plant.CreateDefaultContext()
        self._body = plant.GetBodyByName("plug")
        self._end = X_W_end
        self.DeclareVectorInputPort("state", plant.num_positions() + plant.num_velocities())
        self.DeclareAbstractOutputPort("spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
                                       self._calc)

    def target(self, t: float) -> RigidTransform:
        s = min(-0.06 + 0.03 * t, 0.015)  # along the plug's own x, from the end
        return self._end @ RigidTransform([s, 0.0, 0.0])

    def _calc(self, context, output):
        plant, ctx = self._plant, self._context
        plant.SetPositionsAndVelocities(ctx, self.get_input_port().Eval(context))
        X = self._body.EvalPoseInWorld(ctx)
        V = self._body.EvalSpatialVelocityInWorld(ctx)
        T = self.target(context.get_time())
        error = (T.rotation() @ X.rotation().inverse()).ToAngleAxis()
        torque = 6.0 * error.angle() * error.axis() - 0.05 * V.rotational()
        force = 400.0 * (T.translation() - X.translation()) - 10.0 * V.translational()
        force[2] += self._body.get_mass(ctx) * 9.81
        push = ExternallyAppliedSpatialForce()
        push.body_index = self._body.index()
        push.p_BoBq_B = np.zeros(3)
        push.F_Bq_W = SpatialForce(torque, force)
        output.set_value([push])


def _place_plug(plant, context, X_WP: RigidTransform) -> None:
    """Puts the plug at X_WP (its free joint hangs from the socket it starts in)."""
    (joint,) = [plant.get_joint(j) for j in plant.GetJointIndices(plant.GetModelInstanceByName("plug"))]
    X_WF = joint.frame_on_parent().CalcPoseInWorld(context)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("plug"), X_WF.inverse() @ X_WP)


def _plug_world(hold: Callable[[object, object], RigidTransform] | None = None,
                pull: Callable[[object, object], LeafSystem] | None = None):
    """The surprise_plug scenario's world without the robot: the wall, the
    sockets, the plug and its cable; ``hold(plant, context)`` gives the end of
    the line a hand carries the plug along, ``pull(plant, context)`` makes
    another system of forces on it (None: nobody holds it)."""
    from pydrake.multibody.parsing import ProcessModelDirectives

    scenario = load_scenario("surprise_plug", trial=1)
    builder = DiagramBuilder()
    plant, _ = AddMultibodyPlant(MultibodyPlantConfig(time_step=0.001), builder)
    parser = Parser(plant)
    parser.package_map().AddMap(make_package_map())
    ProcessModelDirectives(scenario.model_directives(), plant, parser)
    plant.Finalize()
    sources = []
    mechanisms = builder.AddSystem(Mechanisms(plant, scenario.mechanisms))
    builder.Connect(plant.get_state_output_port(), mechanisms.get_input_port())
    sources.append(mechanisms.get_output_port())
    hand = None
    if hold is not None:
        hand = builder.AddSystem(_HeldPlug(plant, hold(plant, plant.CreateDefaultContext())))
        builder.Connect(plant.get_state_output_port(), hand.get_input_port())
        builder.Connect(hand.get_output_port(), plant.get_applied_spatial_force_input_port())
    elif pull is not None:
        puller = builder.AddSystem(pull(plant, plant.CreateDefaultContext()))
        builder.Connect(puller.get_output_port(), plant.get_applied_spatial_force_input_port())
    adder = builder.AddSystem(Adder(len(sources), plant.num_velocities()))
    for k, port in enumerate(sources):
        builder.Connect(port, adder.get_input_port(k))
    builder.Connect(adder.get_output_port(), plant.get_applied_generalized_force_input_port())
    simulator = Simulator(builder.Build())
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    if hand is not None:  # the plug starts in the hand, at the line's start
        _place_plug(plant, context, hand.target(0.0))
    return simulator, plant, context


def _into_b(offset=(0.0, 0.0), tilt_deg: float = 0.0):
    def end(plant, context):
        X_WS = plant.GetFrameByName("socket", plant.GetModelInstanceByName("socket_b")).CalcPoseInWorld(context)
        seated = make_affordance("socket", "socket").frame_pose("seated")
        return X_WS @ seated @ RigidTransform(RotationMatrix.MakeZRotation(math.radians(tilt_deg)),
                                              [0.0, *offset])
    return end


def test_the_plug_starts_seated_in_the_first_socket_and_stays_there():
    simulator, plant, context = _plug_world()
    simulator.AdvanceTo(1.0)
    assert plug_truth(plant, context, "socket_a").seated()
    assert not plug_truth(plant, context, "socket_b").seated()


def test_a_plug_pushed_in_on_the_axis_seats_and_one_a_little_off_is_guided_in_by_the_chamfer():
    for offset in ((0.0, 0.0), (0.003, -0.002)):  # 1 mm of clearance each side: the second meets the chamfer
        simulator, plant, context = _plug_world(_into_b(offset))
        simulator.AdvanceTo(3.0)
        truth = plug_truth(plant, context, "socket_b")
        assert truth.seated(), (offset, truth)


# On the rim, outside the chamfer (bore 30 mm, prong 28, chamfer 6: the geometry's capture is 7 mm).
# Measured: the sim's contact with the chamfer's thin faces draws a tip in from as far as 16 mm off.
@pytest.mark.parametrize("offset, tilt_deg", [((0.02, 0.0), 0.0), ((0.0, 0.0), 12.0)])
def test_a_plug_pushed_off_the_axis_does_not_seat(offset, tilt_deg):
    simulator, plant, context = _plug_world(_into_b(offset, tilt_deg))
    simulator.AdvanceTo(3.0)
    assert not plug_truth(plant, context, "socket_b").seated()


def test_a_plug_let_go_hangs_from_its_cable():
    simulator, plant, context = _plug_world()
    X = plant.GetFrameByName("socket", plant.GetModelInstanceByName("socket_a")).CalcPoseInWorld(context)
    _place_plug(plant, context, X @ RigidTransform([0.3, 0.0, 0.0]))
    simulator.AdvanceTo(3.0)
    height = plant.GetBodyByName("plug").EvalPoseInWorld(context).translation()[2]
    assert 0.05 < height < 0.9  # below where it was let go, well off the floor: on its cable


class _Pull(LeafSystem):
    """A steady pull on the plug's grip straight out of the socket it is in, its weight borne."""

    def __init__(self, plant, direction: np.ndarray, force: float):
        super().__init__()
        self._body, self._f = plant.GetBodyByName("plug"), force * direction
        self._weight = self._body.default_mass() * 9.81
        self.DeclareAbstractOutputPort("spatial_forces", lambda: AbstractValue.Make([ExternallyAppliedSpatialForce()]),
                                       self._calc)

    def _calc(self, context, output):
        pull = ExternallyAppliedSpatialForce()
        pull.body_index = self._body.index()
        pull.p_BoBq_B = np.array([-0.062, 0.0, 0.0])  # the plug's centre of mass, on its axis
        pull.F_Bq_W = SpatialForce(np.zeros(3), self._f + [0.0, 0.0, self._weight])
        output.set_value([pull])


def _pulled_out(force: float) -> float:
    """How far [m] the plug's tip is from socket_a's bottom after 1 s of a pull of ``force`` [N]."""
    def pull(plant, context):
        X_WS = plant.GetFrameByName("socket", plant.GetModelInstanceByName("socket_a")).CalcPoseInWorld(context)
        return _Pull(plant, X_WS.rotation().col(0), force)

    simulator, plant, context = _plug_world(pull=pull)
    simulator.AdvanceTo(1.0)
    truth = plug_truth(plant, context, "socket_a")
    return truth.depth_error if truth.socket else math.inf


def test_the_sockets_contacts_hold_a_seated_plug_against_a_pull_short_of_their_hold():
    assert _pulled_out(8.0) < 0.002  # the detent's 15 N hold
    assert _pulled_out(30.0) > 0.02  # past it, out it comes


def test_the_plug_scenario_lists_its_sockets_contacts_and_a_detent_without_sockets_is_refused(tmp_path):
    (detent,) = load_scenario("surprise_plug").mechanisms.detents
    assert detent.sockets == ["socket_a::socket", "socket_b::socket"]
    bad = tmp_path / "bad.scenario.yaml"
    bad.write_text("include: atlas_on_ground\nname: bad\nmechanisms:\n  detents:\n    - {model: plug}\ndirectives: []\n")
    with pytest.raises(ConfigError, match=r"mechanisms\.detents\[0\]\.sockets.*name the sockets"):
        load_scenario(bad)
