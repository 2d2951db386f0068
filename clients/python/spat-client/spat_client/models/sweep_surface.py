from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SweepSurface")



@_attrs_define
class SweepSurface:
    """ 
        Attributes:
            items (list[str]):
            surface (str):
            learn (bool | None | Unset): `false`: only track this surface's observation (see [`SweepInput::learn`]).
     """

    items: list[str]
    surface: str
    learn: bool | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        items = self.items



        surface = self.surface

        learn: bool | None | Unset
        if isinstance(self.learn, Unset):
            learn = UNSET
        else:
            learn = self.learn


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "surface": surface,
        })
        if learn is not UNSET:
            field_dict["learn"] = learn

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        items = cast(list[str], d.pop("items"))


        surface = d.pop("surface")

        def _parse_learn(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        learn = _parse_learn(d.pop("learn", UNSET))


        sweep_surface = cls(
            items=items,
            surface=surface,
            learn=learn,
        )

        return sweep_surface

