from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose





T = TypeVar("T", bound="WorldPose")



@_attrs_define
class WorldPose:
    """ The pose of an item's model in the world frame, for one instance of its reference.

        Attributes:
            frame (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            pose (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            reference_instance (str): Surface name, POI instance name, or `item#index`.
     """

    frame: Pose
    pose: Pose
    reference_instance: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        frame = self.frame.to_dict()

        pose = self.pose.to_dict()

        reference_instance = self.reference_instance


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "frame": frame,
            "pose": pose,
            "reference_instance": reference_instance,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        frame = Pose.from_dict(d.pop("frame"))




        pose = Pose.from_dict(d.pop("pose"))




        reference_instance = d.pop("reference_instance")

        world_pose = cls(
            frame=frame,
            pose=pose,
            reference_instance=reference_instance,
        )


        world_pose.additional_properties = d
        return world_pose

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
