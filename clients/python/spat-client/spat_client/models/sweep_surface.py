from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="SweepSurface")



@_attrs_define
class SweepSurface:
    """ 
        Attributes:
            items (list[str]):
            surface (str):
     """

    items: list[str]
    surface: str





    def to_dict(self) -> dict[str, Any]:
        items = self.items



        surface = self.surface


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "surface": surface,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        items = cast(list[str], d.pop("items"))


        surface = d.pop("surface")

        sweep_surface = cls(
            items=items,
            surface=surface,
        )

        return sweep_surface

