from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose
  from ..models.reference import Reference





T = TypeVar("T", bound="GroundedStep")



@_attrs_define
class GroundedStep:
    """ A plan step's pose in the world.

        Attributes:
            item (str):
            reference (Reference): A reference frame: a surface by name, a POI by type, or an item by type.
            pose (None | Pose | Unset):
            reference_instance (None | str | Unset): The reference instance used (surface, POI instance, or `item#k`).
     """

    item: str
    reference: Reference
    pose: None | Pose | Unset = UNSET
    reference_instance: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        item = self.item

        reference = self.reference.to_dict()

        pose: dict[str, Any] | None | Unset
        if isinstance(self.pose, Unset):
            pose = UNSET
        elif isinstance(self.pose, Pose):
            pose = self.pose.to_dict()
        else:
            pose = self.pose

        reference_instance: None | str | Unset
        if isinstance(self.reference_instance, Unset):
            reference_instance = UNSET
        else:
            reference_instance = self.reference_instance


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "reference": reference,
        })
        if pose is not UNSET:
            field_dict["pose"] = pose
        if reference_instance is not UNSET:
            field_dict["reference_instance"] = reference_instance

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        from ..models.reference import Reference # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        reference = Reference.from_dict(d.pop("reference"))




        def _parse_pose(data: object) -> None | Pose | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                pose_type_0 = Pose.from_dict(data)



                return pose_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Pose | Unset, data)

        pose = _parse_pose(d.pop("pose", UNSET))


        def _parse_reference_instance(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        reference_instance = _parse_reference_instance(d.pop("reference_instance", UNSET))


        grounded_step = cls(
            item=item,
            reference=reference,
            pose=pose,
            reference_instance=reference_instance,
        )


        grounded_step.additional_properties = d
        return grounded_step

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
