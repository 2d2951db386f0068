from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.model import Model
  from ..models.pose import Pose
  from ..models.world_pose import WorldPose





T = TypeVar("T", bound="Hypothesis")



@_attrs_define
class Hypothesis:
    """ Answer of the Eq. 5.1 query.

        Attributes:
            model (Model): One placement model λ: item i relative to reference o, from the GMM of D(i | o).
            pose_in_reference (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            world (list[WorldPose]): One world pose per instance of the reference (empty without a world).
     """

    model: Model
    pose_in_reference: Pose
    world: list[WorldPose]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.model import Model # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.world_pose import WorldPose # noqa: PLC0415
        model = self.model.to_dict()

        pose_in_reference = self.pose_in_reference.to_dict()

        world = []
        for world_item_data in self.world:
            world_item = world_item_data.to_dict()
            world.append(world_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "model": model,
            "pose_in_reference": pose_in_reference,
            "world": world,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.model import Model # noqa: PLC0415
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.world_pose import WorldPose # noqa: PLC0415
        d = dict(src_dict)
        model = Model.from_dict(d.pop("model"))




        pose_in_reference = Pose.from_dict(d.pop("pose_in_reference"))




        world = []
        _world = d.pop("world")
        for world_item_data in (_world):
            world_item = WorldPose.from_dict(world_item_data)



            world.append(world_item)


        hypothesis = cls(
            model=model,
            pose_in_reference=pose_in_reference,
            world=world,
        )


        hypothesis.additional_properties = d
        return hypothesis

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
