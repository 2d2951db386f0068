from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="SessionRecord")



@_attrs_define
class SessionRecord:
    """ 
        Attributes:
            configuration_id (int):
            created_at (int): Epoch milliseconds (UTC).
            id (int):
            source (str): `crowd` or `import`.
            task_id (int):
            completed_at (int | None | Unset): Epoch milliseconds (UTC).
            completion_code (None | str | Unset):
            external_id (None | str | Unset):
     """

    configuration_id: int
    created_at: int
    id: int
    source: str
    task_id: int
    completed_at: int | None | Unset = UNSET
    completion_code: None | str | Unset = UNSET
    external_id: None | str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        configuration_id = self.configuration_id

        created_at = self.created_at

        id = self.id

        source = self.source

        task_id = self.task_id

        completed_at: int | None | Unset
        if isinstance(self.completed_at, Unset):
            completed_at = UNSET
        else:
            completed_at = self.completed_at

        completion_code: None | str | Unset
        if isinstance(self.completion_code, Unset):
            completion_code = UNSET
        else:
            completion_code = self.completion_code

        external_id: None | str | Unset
        if isinstance(self.external_id, Unset):
            external_id = UNSET
        else:
            external_id = self.external_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "configuration_id": configuration_id,
            "created_at": created_at,
            "id": id,
            "source": source,
            "task_id": task_id,
        })
        if completed_at is not UNSET:
            field_dict["completed_at"] = completed_at
        if completion_code is not UNSET:
            field_dict["completion_code"] = completion_code
        if external_id is not UNSET:
            field_dict["external_id"] = external_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        configuration_id = d.pop("configuration_id")

        created_at = d.pop("created_at")

        id = d.pop("id")

        source = d.pop("source")

        task_id = d.pop("task_id")

        def _parse_completed_at(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        completed_at = _parse_completed_at(d.pop("completed_at", UNSET))


        def _parse_completion_code(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        completion_code = _parse_completion_code(d.pop("completion_code", UNSET))


        def _parse_external_id(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        external_id = _parse_external_id(d.pop("external_id", UNSET))


        session_record = cls(
            configuration_id=configuration_id,
            created_at=created_at,
            id=id,
            source=source,
            task_id=task_id,
            completed_at=completed_at,
            completion_code=completion_code,
            external_id=external_id,
        )


        session_record.additional_properties = d
        return session_record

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
