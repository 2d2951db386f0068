from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.footprint import Footprint





T = TypeVar("T", bound="NewItem")



@_attrs_define
class NewItem:
    """ 
        Attributes:
            footprint (Footprint): Extent of a surface or POI, centred on its frame's origin: `width` along x, `depth` along
                y.
            name (str):
     """

    footprint: Footprint
    name: str





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        footprint = self.footprint.to_dict()

        name = self.name


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "footprint": footprint,
            "name": name,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        d = dict(src_dict)
        footprint = Footprint.from_dict(d.pop("footprint"))




        name = d.pop("name")

        new_item = cls(
            footprint=footprint,
            name=name,
        )

        return new_item

