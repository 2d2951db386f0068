from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast
import datetime






T = TypeVar("T", bound="SnapshotInput")



@_attrs_define
class SnapshotInput:
    """ What a robot saw on one surface.

        Attributes:
            items (list[str]): Items seen on the surface (may be empty; an item listed twice counts once).
            surface (str):
            learn (bool | None | Unset): `false`: only track — update last-seen times and presence, not μ or the counts
                (the thesis's test phase). Default `true`: learn (Alg. 5).
            observed_at (datetime.datetime | int | None | Unset):
     """

    items: list[str]
    surface: str
    learn: bool | None | Unset = UNSET
    observed_at: datetime.datetime | int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        items = self.items



        surface = self.surface

        learn: bool | None | Unset
        if isinstance(self.learn, Unset):
            learn = UNSET
        else:
            learn = self.learn

        observed_at: int | None | str | Unset
        if isinstance(self.observed_at, Unset):
            observed_at = UNSET
        elif isinstance(self.observed_at, datetime.datetime):
            observed_at = self.observed_at.isoformat()
        else:
            observed_at = self.observed_at


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "surface": surface,
        })
        if learn is not UNSET:
            field_dict["learn"] = learn
        if observed_at is not UNSET:
            field_dict["observed_at"] = observed_at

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


        def _parse_observed_at(data: object) -> datetime.datetime | int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                componentsschemas_time_input_type_1 = datetime.datetime.fromisoformat(data)



                return componentsschemas_time_input_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(datetime.datetime | int | None | Unset, data)

        observed_at = _parse_observed_at(d.pop("observed_at", UNSET))


        snapshot_input = cls(
            items=items,
            surface=surface,
            learn=learn,
            observed_at=observed_at,
        )

        return snapshot_input

