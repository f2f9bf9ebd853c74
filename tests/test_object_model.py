"""Property sets, the object model, affordances and scene files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from drake_director.core.affordance_manager import AffordanceManager
from drake_director.core.affordances import AFFORDANCE_TYPES, FrameItem, from_data, make_affordance, to_data
from drake_director.core.object_model import Item, ObjectModel, ObjectModelError
from drake_director.core.properties import PropertyError, PropertySet
from drake_director.core.scene_file import ParameterItem, SceneFileError, load_scene, save_scene, scene_data


# -- properties ---------------------------------------------------------------------
def make_props() -> PropertySet:
    props = PropertySet(owner="valve")
    props.add("radius", 0.18, minimum=0.01, maximum=1.0, step=0.01, decimals=3, unit="m")
    props.add("spokes", 3, minimum=0, maximum=8)
    props.add("side", "left", choices=("left", "right"))
    props.add("auto_fit", False)
    props.add("label", "valve")
    props.add("position", (1.0, 0.0, 1.0), kind="vector")
    props.add("color", (1.0, 0.0, 0.0), kind="color")
    props.add("fit_quality", 0.0, read_only=True)
    props.add("secret", 1.0, hidden=True)
    return props


@pytest.mark.parametrize("name, value, message", [
    ("radius", 0.0, r"'valve': property 'radius' cannot be 0.0: the minimum is 0.01 m"),
    ("radius", 2.0, r"the maximum is 1.0 m"),
    ("radius", "big", r"expected a number"),
    ("radius", float("nan"), r"expected a finite number"),
    ("radius", True, r"expected a number"),
    ("spokes", 2.5, r"expected a whole number"),
    ("side", "middle", r"choose one of left, right"),
    ("auto_fit", 1, r"expected true or false"),
    ("label", 3, r"expected text"),
    ("position", (1.0, 2.0), r"expected 3 numbers, got 2"),
    ("position", 5, r"expected 3 numbers"),
    ("color", (2.0, 0.0, 0.0), r"the maximum is 1.0"),
    ("fit_quality", 1.0, r"property 'fit_quality' is read-only"),
    ("nonesuch", 1.0, r"'valve': has no property 'nonesuch'; it has: radius, spokes"),
])
def test_bad_values_are_refused_with_what_is_accepted_and_nothing_changes(name, value, message):
    props = make_props()
    before = props.values()
    with pytest.raises(PropertyError, match=message):
        props.set(name, value)
    assert props.values() == before


def test_attributes_and_order_are_kept_and_changes_notify():
    props = make_props()
    assert props.names()[:3] == ["radius", "spokes", "side"]
    radius = props.property("radius")
    assert (radius.minimum, radius.maximum, radius.step, radius.decimals, radius.unit) == (0.01, 1.0, 0.01, 3, "m")
    assert props.property("side").choices == ("left", "right") and props.property("secret").hidden
    changes = []
    disconnect = props.connect(lambda p, n, old, new: changes.append((n, old, new)))
    assert props.set("radius", 0.2) and not props.set("radius", 0.2)  # no change, no notice
    props.set("position", [1, 2, 3])
    assert props.get("position") == (1.0, 2.0, 3.0)
    props.set("fit_quality", 0.9, force=True)  # owning code may update read-only figures
    disconnect()
    props.set("radius", 0.3)
    assert changes == [("radius", 0.18, 0.2), ("position", (1.0, 0.0, 1.0), (1.0, 2.0, 3.0)),
                       ("fit_quality", 0.0, 0.9)]


def test_update_validates_everything_before_changing_anything():
    props = make_props()
    with pytest.raises(PropertyError, match="side"):
        props.update({"radius": 0.5, "side": "middle"})
    assert props.get("radius") == 0.18


# -- object model -------------------------------------------------------------------
def test_items_are_found_by_id_and_path_and_events_fire():
    model = ObjectModel()
    events = []
    model.connect("added", lambda item: events.append(("added", item.name)))
    model.connect("removed", lambda item: events.append(("removed", item.name)))
    model.connect("changed", lambda item, name, old, new: events.append(("changed", item.name, name, new)))
    was_in = {}
    model.connect("removed", lambda item: was_in.__setitem__(item.name, item.parent and item.parent.name))
    manager = AffordanceManager(model)
    valve = manager.create("ring", "valve", RigidTransform([1.0, 0.0, 1.0]))
    assert model.find(valve.id) is valve
    assert model.find_by_path("affordances/valve") is valve
    assert model.find_by_path("affordances/valve/grasp") is valve.frame("grasp")
    assert valve.frame("grasp").path() == "affordances/valve/grasp"
    valve.properties.set("radius", 0.2)
    assert ("changed", "valve", "radius", 0.2) in events
    # The derived frames followed the new radius, and said so.
    assert ("changed", "grasp", "position", pytest.approx((0.2, 0.0, 0.0))) in events
    look = valve.add_frame("look", RigidTransform([0.0, 0.0, 0.5]))
    model.remove(look)  # a listener still sees where a removed item was; afterwards it is cut loose
    assert was_in["look"] == "valve" and look.parent is None and "look" not in valve.frames()
    model.remove(valve)
    assert events[-1] == ("removed", "valve") and ("removed", "grasp") in events
    assert was_in["valve"] == "affordances" and valve.parent is None
    with pytest.raises(ObjectModelError, match="no item has id"):
        model.find(valve.id)
    with pytest.raises(ObjectModelError, match="'affordances' has no child 'valve'; it has: none"):
        model.find_by_path("affordances/valve")


def test_item_actions_and_renaming():
    model = ObjectModel()
    item = model.add(Item("thing"), model.container("frames"))
    calls = []
    item.actions["reset"] = lambda: calls.append("reset")
    item.actions["reset"]()
    item.properties.set("name", "renamed")
    assert calls == ["reset"] and model.find_by_path("frames/renamed") is item
    with pytest.raises(PropertyError, match="'renamed': property 'visible' cannot be 'yes'"):
        item.properties.set("visible", "yes")
    with pytest.raises(ObjectModelError, match="already in the model"):
        model.add(item)


def test_two_affordances_with_one_name_need_an_id():
    manager = AffordanceManager(ObjectModel())
    a = manager.create("box", "block")
    manager.create("box", "block")
    with pytest.raises(ObjectModelError, match="2 affordances are named 'block'; use an id"):
        manager.get("block")
    assert manager.get(a.id) is a
    with pytest.raises(ObjectModelError, match="no affordance 'door'; there are: block, block"):
        manager.get("door")


# -- affordances ---------------------------------------------------------------------
@pytest.mark.parametrize("type_name", sorted(AFFORDANCE_TYPES))
def test_every_type_round_trips_as_plain_data_and_its_frames_move_with_it(type_name):
    X = RigidTransform(RollPitchYaw(0.1, -0.2, 0.3), [1.0, 2.0, 0.5])
    aff = make_affordance(type_name, f"a {type_name}", X)
    data = to_data(aff)
    copy = from_data(data)
    assert to_data(copy) == data and copy.id == aff.id
    np.testing.assert_allclose(aff.pose().GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-12)
    if type_name != "mesh":
        X_WB, size = aff.bounding_box()
        assert np.all(size > 0)
    for name, frame in aff.frames().items():
        before = frame.world_pose()
        shift = RigidTransform([0.5, -0.25, 0.1])
        aff.set_pose(shift @ X)
        after = frame.world_pose()
        np.testing.assert_allclose(after.GetAsMatrix4(), (shift @ before).GetAsMatrix4(), atol=1e-9)
        aff.set_pose(X)


def test_ring_frames_follow_its_dimensions_and_face_the_wheel():
    ring = make_affordance("ring", "valve", RigidTransform([1.0, 0.0, 1.0]), radius=0.2, grasp_angle=90.0)
    grasp = ring.frame("grasp").local_pose()
    np.testing.assert_allclose(grasp.translation(), [0.0, 0.2, 0.0], atol=1e-12)
    # Approach (the grasp frame's +y) points into the wheel, along body -z.
    np.testing.assert_allclose(grasp.rotation().col(1), [0.0, 0.0, -1.0], atol=1e-12)
    pre = ring.frame("pregrasp").local_pose()
    np.testing.assert_allclose(pre.translation() - grasp.translation(), [0.0, 0.0, 0.12], atol=1e-12)
    ring.properties.set("pregrasp_distance", 0.2)
    np.testing.assert_allclose(ring.frame("pregrasp").local_pose().translation(), [0.0, 0.2, 0.2], atol=1e-12)
    left, right = ring.frame("stance_left").local_pose(), ring.frame("stance_right").local_pose()
    assert left.translation()[1] < 0 < right.translation()[1]  # stand right of it to use the left hand
    assert ring.frame("grasp").derived
    with pytest.raises(PropertyError, match="read-only"):
        ring.frame("grasp").properties.set("derived", False)


def test_operator_frames_are_kept_and_unknown_dimensions_are_refused():
    door = make_affordance("door", "door")
    door.add_frame("push here", RigidTransform([0.0, 0.1, 1.2]))
    assert "push here" in from_data(to_data(door)).frames()
    with pytest.raises(ObjectModelError, match="already has a frame 'push here'"):
        door.add_frame("push here", RigidTransform())
    with pytest.raises(PropertyError, match="a box has no dimension radius; it has: size"):
        make_affordance("box", "b", radius=1.0)
    with pytest.raises(PropertyError, match="unknown affordance type 'torus'; choose one of box"):
        make_affordance("torus", "t")
    with pytest.raises(ObjectModelError, match="no frame 'grasp '; it has: handle, handle_axis, grasp"):
        door.frame("grasp ")


# -- scene files ------------------------------------------------------------------------
def full_scene() -> ObjectModel:
    model = ObjectModel()
    manager = AffordanceManager(model)
    rng = np.random.default_rng(3)
    named = {}
    for k, type_name in enumerate(sorted(AFFORDANCE_TYPES)):
        X = RigidTransform(RollPitchYaw(*rng.uniform(-1, 1, 3)), rng.uniform(-2, 2, 3))
        aff = manager.create(type_name, f"{type_name} {k}", X)
        aff.properties.set("alpha", float(rng.uniform(0, 1)))
        named[type_name] = aff
    named["ring"].add_frame("operator", RigidTransform(RollPitchYaw(0.1, 0.2, 0.3), [0.1, 0.2, 0.3]))
    named["mesh"].properties.set("filename", "package://drake_director_models/atlas/meshes/head.obj")
    model.add(FrameItem("goal", RigidTransform([3.0, 1.0, 0.0])), model.container("frames"))
    params = ParameterItem("valve")
    params.properties.add("side", "right", choices=("left", "right"))
    params.properties.add("turn", 90.0, minimum=0.0, maximum=360.0, unit="deg")
    params.properties.add("hull", ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0)), kind="points")
    model.add(params, model.container("parameters"))
    return model


def test_a_scene_saves_and_loads_without_loss(tmp_path):
    model = full_scene()
    path = save_scene(model, tmp_path / "scene.yaml")
    loaded = ObjectModel()
    load_scene(loaded, path)
    assert scene_data(loaded) == scene_data(model)
    params = loaded.find_by_path("parameters/valve").properties
    assert params.property("side").choices == ("left", "right") and params.property("turn").unit == "deg"
    with pytest.raises(PropertyError, match="the maximum is 360.0 deg"):
        params.set("turn", 400.0)


@pytest.mark.parametrize("edit, message", [
    (lambda text: "just: text\n", r"not a drake-director scene"),
    (lambda text: text.replace("version: 1", "version: 7"), r"scene version 7 is not supported"),
    (lambda text: text.replace("radius: 0.18", "radius: -1.0"), r"affordances\[\d+\]: 'ring \d+': property 'radius' "
                                                                 r"cannot be -1.0: the minimum is 0.001 m"),
    (lambda text: text.replace("type: ring", "type: torus"), r"unknown affordance type 'torus'"),
    (lambda text: text + "  - [unclosed\n", r"cannot read the scene"),
])
def test_a_bad_scene_file_is_refused_and_the_model_keeps_what_it_had(tmp_path, edit, message):
    model = full_scene()
    path = save_scene(model, tmp_path / "scene.yaml")
    path.write_text(edit(path.read_text()))
    target = full_scene()
    target.container("affordances").children[0].properties.set("name", "mine")
    before = scene_data(target)
    with pytest.raises(SceneFileError, match=message):
        load_scene(target, path)
    assert scene_data(target) == before


def test_loading_a_scene_keeps_a_loaded_sequences_parameter_item(tmp_path):
    model = full_scene()
    params = model.find_by_path("parameters/valve")
    save_scene(model, tmp_path / "scene.yaml")
    params.properties.set("turn", 45.0)
    load_scene(model, tmp_path / "scene.yaml")
    assert model.find_by_path("parameters/valve") is params and params.properties.get("turn") == 90.0
    assert math.isclose(model.find_by_path("frames/goal").world_pose().translation()[0], 3.0)
