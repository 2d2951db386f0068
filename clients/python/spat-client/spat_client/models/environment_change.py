from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="EnvironmentChange")



@_attrs_define
class EnvironmentChange:
    """ Changes to a living environment: items and surfaces added, or retired (their history
    and models are kept; they are no longer observed or suggested). Adding a retired name
    brings it back with its history.

        Attributes:
            add_items (list[str] | Unset):
            add_surfaces (list[str] | Unset):
            retire_items (list[str] | Unset):
            retire_surfaces (list[str] | Unset):
     """

    add_items: list[str] | Unset = UNSET
    add_surfaces: list[str] | Unset = UNSET
    retire_items: list[str] | Unset = UNSET
    retire_surfaces: list[str] | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        add_items: list[str] | Unset = UNSET
        if not isinstance(self.add_items, Unset):
            add_items = self.add_items



        add_surfaces: list[str] | Unset = UNSET
        if not isinstance(self.add_surfaces, Unset):
            add_surfaces = self.add_surfaces



        retire_items: list[str] | Unset = UNSET
        if not isinstance(self.retire_items, Unset):
            retire_items = self.retire_items



        retire_surfaces: list[str] | Unset = UNSET
        if not isinstance(self.retire_surfaces, Unset):
            retire_surfaces = self.retire_surfaces




        field_dict: dict[str, Any] = {}

        field_dict.update({
        })
        if add_items is not UNSET:
            field_dict["add_items"] = add_items
        if add_surfaces is not UNSET:
            field_dict["add_surfaces"] = add_surfaces
        if retire_items is not UNSET:
            field_dict["retire_items"] = retire_items
        if retire_surfaces is not UNSET:
            field_dict["retire_surfaces"] = retire_surfaces

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        add_items = cast(list[str], d.pop("add_items", UNSET))


        add_surfaces = cast(list[str], d.pop("add_surfaces", UNSET))


        retire_items = cast(list[str], d.pop("retire_items", UNSET))


        retire_surfaces = cast(list[str], d.pop("retire_surfaces", UNSET))


        environment_change = cls(
            add_items=add_items,
            add_surfaces=add_surfaces,
            retire_items=retire_items,
            retire_surfaces=retire_surfaces,
        )

        return environment_change

