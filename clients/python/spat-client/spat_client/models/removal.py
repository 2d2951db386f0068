from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="Removal")



@_attrs_define
class Removal:
    """ A removal detected by a snapshot (or reported by the robot).

        Attributes:
            item (str):
            surface (str):
            mu (float | None | Unset):
            t_f (float | None | Unset): t_f folded into μ (ms); `None` in track-only mode.
     """

    item: str
    surface: str
    mu: float | None | Unset = UNSET
    t_f: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        item = self.item

        surface = self.surface

        mu: float | None | Unset
        if isinstance(self.mu, Unset):
            mu = UNSET
        else:
            mu = self.mu

        t_f: float | None | Unset
        if isinstance(self.t_f, Unset):
            t_f = UNSET
        else:
            t_f = self.t_f


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "item": item,
            "surface": surface,
        })
        if mu is not UNSET:
            field_dict["mu"] = mu
        if t_f is not UNSET:
            field_dict["t_f"] = t_f

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        item = d.pop("item")

        surface = d.pop("surface")

        def _parse_mu(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        mu = _parse_mu(d.pop("mu", UNSET))


        def _parse_t_f(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        t_f = _parse_t_f(d.pop("t_f", UNSET))


        removal = cls(
            item=item,
            surface=surface,
            mu=mu,
            t_f=t_f,
        )


        removal.additional_properties = d
        return removal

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
