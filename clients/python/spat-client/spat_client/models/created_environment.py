from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.environment_record import EnvironmentRecord





T = TypeVar("T", bound="CreatedEnvironment")



@_attrs_define
class CreatedEnvironment:
    """ A created environment with its robot token (shown once).

        Attributes:
            environment (EnvironmentRecord):
            robot_token (str): Send as `Authorization: Bearer <robot_token>` when posting snapshots.
     """

    environment: EnvironmentRecord
    robot_token: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.environment_record import EnvironmentRecord # noqa: PLC0415
        environment = self.environment.to_dict()

        robot_token = self.robot_token


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "environment": environment,
            "robot_token": robot_token,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.environment_record import EnvironmentRecord # noqa: PLC0415
        d = dict(src_dict)
        environment = EnvironmentRecord.from_dict(d.pop("environment"))




        robot_token = d.pop("robot_token")

        created_environment = cls(
            environment=environment,
            robot_token=robot_token,
        )


        created_environment.additional_properties = d
        return created_environment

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
