from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.configuration_view import ConfigurationView





T = TypeVar("T", bound="WorldView")



@_attrs_define
class WorldView:
    """ A world as `GET /api/v1/worlds/{id}` returns it: every configuration with its layout,
    in the shape `POST /api/v1/worlds` takes.

        Attributes:
            configurations (list[ConfigurationView]):
            created_at (int): Epoch milliseconds.
            description (str):
            id (int):
            name (str):
     """

    configurations: list[ConfigurationView]
    created_at: int
    description: str
    id: int
    name: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.configuration_view import ConfigurationView # noqa: PLC0415
        configurations = []
        for configurations_item_data in self.configurations:
            configurations_item = configurations_item_data.to_dict()
            configurations.append(configurations_item)



        created_at = self.created_at

        description = self.description

        id = self.id

        name = self.name


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "configurations": configurations,
            "created_at": created_at,
            "description": description,
            "id": id,
            "name": name,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.configuration_view import ConfigurationView # noqa: PLC0415
        d = dict(src_dict)
        configurations = []
        _configurations = d.pop("configurations")
        for configurations_item_data in (_configurations):
            configurations_item = ConfigurationView.from_dict(configurations_item_data)



            configurations.append(configurations_item)


        created_at = d.pop("created_at")

        description = d.pop("description")

        id = d.pop("id")

        name = d.pop("name")

        world_view = cls(
            configurations=configurations,
            created_at=created_at,
            description=description,
            id=id,
            name=name,
        )


        world_view.additional_properties = d
        return world_view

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
