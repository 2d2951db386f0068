from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.layout import Layout





T = TypeVar("T", bound="ConfigurationRecord")



@_attrs_define
class ConfigurationRecord:
    """ One world configuration: the thesis's JSON layout with ids.

        Attributes:
            id (int):
            layout (Layout): One instance of a world's layout (thesis §4.2.2).
            name (str):
            world_id (int):
     """

    id: int
    layout: Layout
    name: str
    world_id: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.layout import Layout # noqa: PLC0415
        id = self.id

        layout = self.layout.to_dict()

        name = self.name

        world_id = self.world_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "id": id,
            "layout": layout,
            "name": name,
            "world_id": world_id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.layout import Layout # noqa: PLC0415
        d = dict(src_dict)
        id = d.pop("id")

        layout = Layout.from_dict(d.pop("layout"))




        name = d.pop("name")

        world_id = d.pop("world_id")

        configuration_record = cls(
            id=id,
            layout=layout,
            name=name,
            world_id=world_id,
        )


        configuration_record.additional_properties = d
        return configuration_record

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
