from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose





T = TypeVar("T", bound="ThesisItem")



@_attrs_define
class ThesisItem:
    """ 
        Attributes:
            name (str):
            position (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
     """

    name: str
    position: Pose





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        name = self.name

        position = self.position.to_dict()


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "name": name,
            "position": position,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        name = d.pop("name")

        position = Pose.from_dict(d.pop("position"))




        thesis_item = cls(
            name=name,
            position=position,
        )

        return thesis_item

