from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.hypothesis import Hypothesis
  from ..models.model import Model
  from ..models.pose import Pose





T = TypeVar("T", bound="PlaceResponse")



@_attrs_define
class PlaceResponse:
    """ The answer: the best valid model (or the pinned one), its pose in the reference and
    world frames, its Gaussian, samples, and the other valid hypotheses.

        Attributes:
            alternatives (list[Model]): Every other valid hypothesis whose reference is present, best first.
            hypothesis (Hypothesis): Answer of the Eq. 5.1 query.
            pinned (bool): True when the task's pin for this item chose the model.
            samples (list[Pose]): Samples in the reference frame.
            samples_in_world (list[Pose]): The same samples in the world frame of the first reference instance.
            task_id (int):
            version (int):
     """

    alternatives: list[Model]
    hypothesis: Hypothesis
    pinned: bool
    samples: list[Pose]
    samples_in_world: list[Pose]
    task_id: int
    version: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.hypothesis import Hypothesis # noqa: PLC0415
        from ..models.model import Model # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        alternatives = []
        for alternatives_item_data in self.alternatives:
            alternatives_item = alternatives_item_data.to_dict()
            alternatives.append(alternatives_item)



        hypothesis = self.hypothesis.to_dict()

        pinned = self.pinned

        samples = []
        for samples_item_data in self.samples:
            samples_item = samples_item_data.to_dict()
            samples.append(samples_item)



        samples_in_world = []
        for samples_in_world_item_data in self.samples_in_world:
            samples_in_world_item = samples_in_world_item_data.to_dict()
            samples_in_world.append(samples_in_world_item)



        task_id = self.task_id

        version = self.version


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "alternatives": alternatives,
            "hypothesis": hypothesis,
            "pinned": pinned,
            "samples": samples,
            "samples_in_world": samples_in_world,
            "task_id": task_id,
            "version": version,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.hypothesis import Hypothesis # noqa: PLC0415
        from ..models.model import Model # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        alternatives = []
        _alternatives = d.pop("alternatives")
        for alternatives_item_data in (_alternatives):
            alternatives_item = Model.from_dict(alternatives_item_data)



            alternatives.append(alternatives_item)


        hypothesis = Hypothesis.from_dict(d.pop("hypothesis"))




        pinned = d.pop("pinned")

        samples = []
        _samples = d.pop("samples")
        for samples_item_data in (_samples):
            samples_item = Pose.from_dict(samples_item_data)



            samples.append(samples_item)


        samples_in_world = []
        _samples_in_world = d.pop("samples_in_world")
        for samples_in_world_item_data in (_samples_in_world):
            samples_in_world_item = Pose.from_dict(samples_in_world_item_data)



            samples_in_world.append(samples_in_world_item)


        task_id = d.pop("task_id")

        version = d.pop("version")

        place_response = cls(
            alternatives=alternatives,
            hypothesis=hypothesis,
            pinned=pinned,
            samples=samples,
            samples_in_world=samples_in_world,
            task_id=task_id,
            version=version,
        )


        place_response.additional_properties = d
        return place_response

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
