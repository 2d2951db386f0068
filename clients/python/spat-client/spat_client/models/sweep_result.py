from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.snapshot_record import SnapshotRecord





T = TypeVar("T", bound="SweepResult")



@_attrs_define
class SweepResult:
    """ The stored snapshots of a sweep or batch, and whether this call stored them.

        Attributes:
            created (bool): False when an idempotent replay returned what an earlier call stored.
            snapshots (list[SnapshotRecord]):
     """

    created: bool
    snapshots: list[SnapshotRecord]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.snapshot_record import SnapshotRecord # noqa: PLC0415
        created = self.created

        snapshots = []
        for snapshots_item_data in self.snapshots:
            snapshots_item = snapshots_item_data.to_dict()
            snapshots.append(snapshots_item)




        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created": created,
            "snapshots": snapshots,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.snapshot_record import SnapshotRecord # noqa: PLC0415
        d = dict(src_dict)
        created = d.pop("created")

        snapshots = []
        _snapshots = d.pop("snapshots")
        for snapshots_item_data in (_snapshots):
            snapshots_item = SnapshotRecord.from_dict(snapshots_item_data)



            snapshots.append(snapshots_item)


        sweep_result = cls(
            created=created,
            snapshots=snapshots,
        )


        sweep_result.additional_properties = d
        return sweep_result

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
