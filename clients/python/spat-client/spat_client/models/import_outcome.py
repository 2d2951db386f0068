from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset







T = TypeVar("T", bound="ImportOutcome")



@_attrs_define
class ImportOutcome:
    """ What a bulk import stored.

        Attributes:
            placements (int):
            replayed (bool): True when this is the stored outcome of an earlier request with the same key.
            sessions (int):
            task_id (int):
     """

    placements: int
    replayed: bool
    sessions: int
    task_id: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        placements = self.placements

        replayed = self.replayed

        sessions = self.sessions

        task_id = self.task_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "placements": placements,
            "replayed": replayed,
            "sessions": sessions,
            "task_id": task_id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        placements = d.pop("placements")

        replayed = d.pop("replayed")

        sessions = d.pop("sessions")

        task_id = d.pop("task_id")

        import_outcome = cls(
            placements=placements,
            replayed=replayed,
            sessions=sessions,
            task_id=task_id,
        )


        import_outcome.additional_properties = d
        return import_outcome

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
