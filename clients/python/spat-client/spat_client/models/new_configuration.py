from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.room_input import RoomInput





T = TypeVar("T", bound="NewConfiguration")



@_attrs_define
class NewConfiguration:
    """ A world configuration to create: a name and the thesis's layout JSON (`rooms` →
    `surface` → `poi`). An `id` (as `GET` returns it) is ignored.

        Attributes:
            name (str):
            rooms (list[RoomInput]):
     """

    name: str
    rooms: list[RoomInput]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.room_input import RoomInput # noqa: PLC0415
        name = self.name

        rooms = []
        for rooms_item_data in self.rooms:
            rooms_item = rooms_item_data.to_dict()
            rooms.append(rooms_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "name": name,
            "rooms": rooms,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.room_input import RoomInput # noqa: PLC0415
        d = dict(src_dict)
        name = d.pop("name")

        rooms = []
        _rooms = d.pop("rooms")
        for rooms_item_data in (_rooms):
            rooms_item = RoomInput.from_dict(rooms_item_data)



            rooms.append(rooms_item)


        new_configuration = cls(
            name=name,
            rooms=rooms,
        )


        new_configuration.additional_properties = d
        return new_configuration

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
