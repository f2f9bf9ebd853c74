"""Atlas's named postures, set on the sim's own plant: no link of the robot
touches another in them (two links pressed together make the arm push
against its posture for as long as it holds it, and slow the sim's contact
solver). The terrain's and egress's ``arms_tucked`` is the exception the
postures file explains: its hands meet and the wrists give until the
fingers rest on each other, and the walking on blocks is tuned with the
arms so; the stairs' ``arms_folded`` is the same fold with the hands clear."""

from __future__ import annotations

import pytest

from drake_director.config.scenario import load_scenario
from drake_director.planning.joint_plans import load_postures
from drake_director.sim.builder import build_sim


class Posed:
    """The sim's plant and scene graph in one context, posed by name."""

    def __init__(self) -> None:
        sim = build_sim(load_scenario("empty", base="floating"), None, control="servo")
        self.plant = sim.plant
        self.scene_graph = sim.diagram.GetSubsystemByName("scene_graph")
        self.root = sim.diagram.CreateDefaultContext()
        self.context = self.plant.GetMyContextFromRoot(self.root)
        self.postures = load_postures(sim.robot.postures_path(), sim.robot.joint_names)
        self.q_default = self.plant.GetPositions(self.context)

    def pose(self, name: str) -> None:
        self.plant.SetPositions(self.context, self.q_default)
        for joint, angle in self.postures[name].items():
            self.plant.GetJointByName(joint).set_angle(self.context, angle)

    def closest_links(self, within: float) -> list[tuple[float, str, str]]:
        """Pairs of the robot's links nearer than ``within`` [m] (the ground left out)."""
        query = self.scene_graph.get_query_output_port().Eval(self.scene_graph.GetMyContextFromRoot(self.root))
        inspector = query.inspector()
        pairs = []
        for p in query.ComputeSignedDistancePairwiseClosestPoints(within):
            names = [self.plant.GetBodyFromFrameId(inspector.GetFrameId(g)).name() for g in (p.id_A, p.id_B)]
            if "ground" not in names:
                pairs.append((round(p.distance, 3), *names))
        return sorted(pairs)


@pytest.fixture(scope="module")
def atlas() -> Posed:
    return Posed()


@pytest.mark.parametrize("name", ["nominal", "hands_ready", "look_down", "arms_folded"])
def test_no_link_touches_another_in_the_named_posture(atlas, name):
    atlas.pose(name)
    assert atlas.closest_links(within=0.0) == []
