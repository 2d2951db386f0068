from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.pose import Pose





T = TypeVar("T", bound="TaskPlacement")



@_attrs_define
class TaskPlacement:
    """ Every placement of a task, with the configuration of its session (for dashboards and
    offline analysis; the crowd page never reads it).

        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            id (int):
            item (str):
            pose (Pose): A planar pose: position in metres and heading in radians, relative to a parent frame.
            seq (int):
            session_id (int):
            surface (str):
            task_id (int):
            configuration_id (int):
     """

    created_at: int
    id: int
    item: str
    pose: Pose
    seq: int
    session_id: int
    surface: str
    task_id: int
    configuration_id: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.pose import Pose # noqa: PLC0415
        created_at = self.created_at

        id = self.id

        item = self.item

        pose = self.pose.to_dict()

        seq = self.seq

        session_id = self.session_id

        surface = self.surface

        task_id = self.task_id

        configuration_id = self.configuration_id


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "id": id,
            "item": item,
            "pose": pose,
            "seq": seq,
            "session_id": session_id,
            "surface": surface,
            "task_id": task_id,
            "configuration_id": configuration_id,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.pose import Pose # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        id = d.pop("id")

        item = d.pop("item")

        pose = Pose.from_dict(d.pop("pose"))




        seq = d.pop("seq")

        session_id = d.pop("session_id")

        surface = d.pop("surface")

        task_id = d.pop("task_id")

        configuration_id = d.pop("configuration_id")

        task_placement = cls(
            created_at=created_at,
            id=id,
            item=item,
            pose=pose,
            seq=seq,
            session_id=session_id,
            surface=surface,
            task_id=task_id,
            configuration_id=configuration_id,
        )


        task_placement.additional_properties = d
        return task_placement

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
