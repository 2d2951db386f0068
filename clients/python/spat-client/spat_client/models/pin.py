from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="Pin")



@_attrs_define
class Pin:
    """ A caller's preferred hypothesis for an item of a task.

        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            item (str):
            reference_kind (str): `surface`, `poi` or `item`.
            reference_name (str):
            task_id (int):
     """

    created_at: int
    item: str
    reference_kind: str
    reference_name: str
    task_id: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        created_at = self.created_at

        item = self.item

        reference_kind = self.reference_kind

        reference_name = self.reference_name

        task_id = self.task_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "item": item,
            "reference_kind": reference_kind,
            "reference_name": reference_name,
            "task_id": task_id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        created_at = d.pop("created_at")

        item = d.pop("item")

        reference_kind = d.pop("reference_kind")

        reference_name = d.pop("reference_name")

        task_id = d.pop("task_id")

        pin = cls(
            created_at=created_at,
            item=item,
            reference_kind=reference_kind,
            reference_name=reference_name,
            task_id=task_id,
        )


        pin.additional_properties = d
        return pin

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
