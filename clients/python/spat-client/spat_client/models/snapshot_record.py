from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast






T = TypeVar("T", bound="SnapshotRecord")



@_attrs_define
class SnapshotRecord:
    """ A stored observation snapshot.

        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            environment_id (int):
            id (int):
            items (list[str]):
            kind (str): `observation`, or `robot_move` for an item the robot moved itself.
            observed_at (int): When the robot looked, epoch ms.
            out_of_order (bool): True when a newer snapshot of this surface was already stored.
            surface (str):
     """

    created_at: int
    environment_id: int
    id: int
    items: list[str]
    kind: str
    observed_at: int
    out_of_order: bool
    surface: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        created_at = self.created_at

        environment_id = self.environment_id

        id = self.id

        items = self.items



        kind = self.kind

        observed_at = self.observed_at

        out_of_order = self.out_of_order

        surface = self.surface


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "environment_id": environment_id,
            "id": id,
            "items": items,
            "kind": kind,
            "observed_at": observed_at,
            "out_of_order": out_of_order,
            "surface": surface,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        created_at = d.pop("created_at")

        environment_id = d.pop("environment_id")

        id = d.pop("id")

        items = cast(list[str], d.pop("items"))


        kind = d.pop("kind")

        observed_at = d.pop("observed_at")

        out_of_order = d.pop("out_of_order")

        surface = d.pop("surface")

        snapshot_record = cls(
            created_at=created_at,
            environment_id=environment_id,
            id=id,
            items=items,
            kind=kind,
            observed_at=observed_at,
            out_of_order=out_of_order,
            surface=surface,
        )


        snapshot_record.additional_properties = d
        return snapshot_record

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
