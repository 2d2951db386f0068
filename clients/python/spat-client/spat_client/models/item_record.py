from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.footprint import Footprint





T = TypeVar("T", bound="ItemRecord")



@_attrs_define
class ItemRecord:
    """ 
        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            footprint (Footprint): Extent of a surface or POI, centred on its frame's origin: `width` along x, `depth` along
                y.
            id (int):
            name (str):
     """

    created_at: int
    footprint: Footprint
    id: int
    name: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.footprint import Footprint # noqa: PLC0415
        created_at = self.created_at

        footprint = self.footprint.to_dict()

        id = self.id

        name = self.name


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "footprint": footprint,
            "id": id,
            "name": name,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.footprint import Footprint # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        footprint = Footprint.from_dict(d.pop("footprint"))




        id = d.pop("id")

        name = d.pop("name")

        item_record = cls(
            created_at=created_at,
            footprint=footprint,
            id=id,
            name=name,
        )


        item_record.additional_properties = d
        return item_record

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
