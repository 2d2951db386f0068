from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast






T = TypeVar("T", bound="NewToken")



@_attrs_define
class NewToken:
    """ A token to mint.

        Attributes:
            name (str): Who holds it or what it is for (1–100 characters).
            scope (str): `read` (one environment or one task), `robot` (one environment) or `researcher`
                (one task, or every task without `task_id`).
            environment_id (int | None | Unset):
            expires_in_seconds (int | None | Unset): Seconds from now until the token is refused (1 s – 10 years); none: no
                expiry.
            task_id (int | None | Unset):
     """

    name: str
    scope: str
    environment_id: int | None | Unset = UNSET
    expires_in_seconds: int | None | Unset = UNSET
    task_id: int | None | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        name = self.name

        scope = self.scope

        environment_id: int | None | Unset
        if isinstance(self.environment_id, Unset):
            environment_id = UNSET
        else:
            environment_id = self.environment_id

        expires_in_seconds: int | None | Unset
        if isinstance(self.expires_in_seconds, Unset):
            expires_in_seconds = UNSET
        else:
            expires_in_seconds = self.expires_in_seconds

        task_id: int | None | Unset
        if isinstance(self.task_id, Unset):
            task_id = UNSET
        else:
            task_id = self.task_id


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "name": name,
            "scope": scope,
        })
        if environment_id is not UNSET:
            field_dict["environment_id"] = environment_id
        if expires_in_seconds is not UNSET:
            field_dict["expires_in_seconds"] = expires_in_seconds
        if task_id is not UNSET:
            field_dict["task_id"] = task_id

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        scope = d.pop("scope")

        def _parse_environment_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        environment_id = _parse_environment_id(d.pop("environment_id", UNSET))


        def _parse_expires_in_seconds(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        expires_in_seconds = _parse_expires_in_seconds(d.pop("expires_in_seconds", UNSET))


        def _parse_task_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        task_id = _parse_task_id(d.pop("task_id", UNSET))


        new_token = cls(
            name=name,
            scope=scope,
            environment_id=environment_id,
            expires_in_seconds=expires_in_seconds,
            task_id=task_id,
        )

        return new_token

