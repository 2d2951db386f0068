from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="GapStats")



@_attrs_define
class GapStats:
    """ Environment-level gap statistics for TP Random: the smallest and largest positive gap
    between consecutive applied snapshots (any surface), in arrival order.

        Attributes:
            snapshots (int):
            last_time (int | None | Unset):
            max_gap (int | None | Unset):
            max_gaps (int | None | Unset): How many gaps are as long as `max_gap`, so that a late snapshot splitting one of
                them can tell whether the largest changes ([`GapStats::with_times`]). Absent from
                statistics stored before it was counted: unknown until a larger gap appears or the
                range is recomputed.
            min_gap (int | None | Unset):
     """

    snapshots: int
    last_time: int | None | Unset = UNSET
    max_gap: int | None | Unset = UNSET
    max_gaps: int | None | Unset = UNSET
    min_gap: int | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        snapshots = self.snapshots

        last_time: int | None | Unset
        if isinstance(self.last_time, Unset):
            last_time = UNSET
        else:
            last_time = self.last_time

        max_gap: int | None | Unset
        if isinstance(self.max_gap, Unset):
            max_gap = UNSET
        else:
            max_gap = self.max_gap

        max_gaps: int | None | Unset
        if isinstance(self.max_gaps, Unset):
            max_gaps = UNSET
        else:
            max_gaps = self.max_gaps

        min_gap: int | None | Unset
        if isinstance(self.min_gap, Unset):
            min_gap = UNSET
        else:
            min_gap = self.min_gap


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "snapshots": snapshots,
        })
        if last_time is not UNSET:
            field_dict["last_time"] = last_time
        if max_gap is not UNSET:
            field_dict["max_gap"] = max_gap
        if max_gaps is not UNSET:
            field_dict["max_gaps"] = max_gaps
        if min_gap is not UNSET:
            field_dict["min_gap"] = min_gap

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        snapshots = d.pop("snapshots")

        def _parse_last_time(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        last_time = _parse_last_time(d.pop("last_time", UNSET))


        def _parse_max_gap(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_gap = _parse_max_gap(d.pop("max_gap", UNSET))


        def _parse_max_gaps(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        max_gaps = _parse_max_gaps(d.pop("max_gaps", UNSET))


        def _parse_min_gap(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        min_gap = _parse_min_gap(d.pop("min_gap", UNSET))


        gap_stats = cls(
            snapshots=snapshots,
            last_time=last_time,
            max_gap=max_gap,
            max_gaps=max_gaps,
            min_gap=min_gap,
        )


        gap_stats.additional_properties = d
        return gap_stats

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
