from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="NewEnvironment")



@_attrs_define
class NewEnvironment:
    """ 
        Attributes:
            items (list[str]): The items it looks for.
            name (str):
            surfaces (list[str]): The surfaces the robot observes.
     """

    items: list[str]
    name: str
    surfaces: list[str]





    def to_dict(self) -> dict[str, Any]:
        items = self.items



        name = self.name

        surfaces = self.surfaces




        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "name": name,
            "surfaces": surfaces,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        items = cast(list[str], d.pop("items"))


        name = d.pop("name")

        surfaces = cast(list[str], d.pop("surfaces"))


        new_environment = cls(
            items=items,
            name=name,
            surfaces=surfaces,
        )

        return new_environment

