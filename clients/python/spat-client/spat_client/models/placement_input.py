from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose





T = TypeVar("T", bound="PlacementInput")



@_attrs_define
class PlacementInput:
    """ One placement posted by the crowd page: the item, the surface, the pose in the surface
    frame and the order within the session.

        Attributes:
            item (str):
            pose (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            seq (int): Sequence number within the session (0 to 9999); a retry with the same number returns
                the stored placement.
            surface (str):
     """

    item: str
    pose: Pose
    seq: int
    surface: str





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        item = self.item

        pose = self.pose.to_dict()

        seq = self.seq

        surface = self.surface


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "item": item,
            "pose": pose,
            "seq": seq,
            "surface": surface,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        item = d.pop("item")

        pose = Pose.from_dict(d.pop("pose"))




        seq = d.pop("seq")

        surface = d.pop("surface")

        placement_input = cls(
            item=item,
            pose=pose,
            seq=seq,
            surface=surface,
        )

        return placement_input

