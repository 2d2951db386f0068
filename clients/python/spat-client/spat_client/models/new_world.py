from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.new_configuration import NewConfiguration
  from ..models.room_input import RoomInput





T = TypeVar("T", bound="NewWorld")



@_attrs_define
class NewWorld:
    """ A world to create: a name and its configurations, or the thesis's world JSON (one
    configuration's `rooms`, optionally with a `name`). What `GET /api/v1/worlds/{id}`
    returns can be posted back as is (`id`, `created_at` and the configurations' ids are
    ignored).

        Attributes:
            configurations (list[NewConfiguration] | None | Unset): One or more configurations (the thesis's crowd study has
                16).
            description (str | Unset):
            name (None | str | Unset): Required with `configurations`; for a bare thesis layout the default is
                `World <first 8 hex digits of the layout's SHA-256>`, so posting the same layout
                twice is a conflict.
            rooms (list[RoomInput] | None | Unset): The thesis's world JSON: one configuration, named `default`.
     """

    configurations: list[NewConfiguration] | None | Unset = UNSET
    description: str | Unset = UNSET
    name: None | str | Unset = UNSET
    rooms: list[RoomInput] | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.new_configuration import NewConfiguration # noqa: PLC0415
        from ..models.room_input import RoomInput # noqa: PLC0415
        configurations: list[dict[str, Any]] | None | Unset
        if isinstance(self.configurations, Unset):
            configurations = UNSET
        elif isinstance(self.configurations, list):
            configurations = []
            for configurations_type_0_item_data in self.configurations:
                configurations_type_0_item = configurations_type_0_item_data.to_dict()
                configurations.append(configurations_type_0_item)


        else:
            configurations = self.configurations

        description = self.description

        name: None | str | Unset
        if isinstance(self.name, Unset):
            name = UNSET
        else:
            name = self.name

        rooms: list[dict[str, Any]] | None | Unset
        if isinstance(self.rooms, Unset):
            rooms = UNSET
        elif isinstance(self.rooms, list):
            rooms = []
            for rooms_type_0_item_data in self.rooms:
                rooms_type_0_item = rooms_type_0_item_data.to_dict()
                rooms.append(rooms_type_0_item)


        else:
            rooms = self.rooms


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
        })
        if configurations is not UNSET:
            field_dict["configurations"] = configurations
        if description is not UNSET:
            field_dict["description"] = description
        if name is not UNSET:
            field_dict["name"] = name
        if rooms is not UNSET:
            field_dict["rooms"] = rooms

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.new_configuration import NewConfiguration # noqa: PLC0415
        from ..models.room_input import RoomInput # noqa: PLC0415
        d = dict(src_dict)
        def _parse_configurations(data: object) -> list[NewConfiguration] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                configurations_type_0 = []
                _configurations_type_0 = data
                for configurations_type_0_item_data in (_configurations_type_0):
                    configurations_type_0_item = NewConfiguration.from_dict(configurations_type_0_item_data)



                    configurations_type_0.append(configurations_type_0_item)

                return configurations_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[NewConfiguration] | None | Unset, data)

        configurations = _parse_configurations(d.pop("configurations", UNSET))


        description = d.pop("description", UNSET)

        def _parse_name(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        name = _parse_name(d.pop("name", UNSET))


        def _parse_rooms(data: object) -> list[RoomInput] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                rooms_type_0 = []
                _rooms_type_0 = data
                for rooms_type_0_item_data in (_rooms_type_0):
                    rooms_type_0_item = RoomInput.from_dict(rooms_type_0_item_data)



                    rooms_type_0.append(rooms_type_0_item)

                return rooms_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[RoomInput] | None | Unset, data)

        rooms = _parse_rooms(d.pop("rooms", UNSET))


        new_world = cls(
            configurations=configurations,
            description=description,
            name=name,
            rooms=rooms,
        )


        new_world.additional_properties = d
        return new_world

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
