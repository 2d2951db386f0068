from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SurfaceClock")



@_attrs_define
class SurfaceClock:
    """ Per-surface bookkeeping: the newest applied snapshot (for out-of-order detection and the
    context model's negative evidence).

        Attributes:
            snapshots (int): Applied snapshots.
            stale (int): Snapshots that arrived out of order (refused by [`apply_snapshot`], or applied by
                replay: [`super::rebuild_surface`]).
            surface (str):
            last_snapshot (int | None | Unset):
     """

    snapshots: int
    stale: int
    surface: str
    last_snapshot: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        snapshots = self.snapshots

        stale = self.stale

        surface = self.surface

        last_snapshot: int | None | Unset
        if isinstance(self.last_snapshot, Unset):
            last_snapshot = UNSET
        else:
            last_snapshot = self.last_snapshot


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "snapshots": snapshots,
            "stale": stale,
            "surface": surface,
        })
        if last_snapshot is not UNSET:
            field_dict["last_snapshot"] = last_snapshot

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        snapshots = d.pop("snapshots")

        stale = d.pop("stale")

        surface = d.pop("surface")

        def _parse_last_snapshot(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        last_snapshot = _parse_last_snapshot(d.pop("last_snapshot", UNSET))


        surface_clock = cls(
            snapshots=snapshots,
            stale=stale,
            surface=surface,
            last_snapshot=last_snapshot,
        )


        surface_clock.additional_properties = d
        return surface_clock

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
