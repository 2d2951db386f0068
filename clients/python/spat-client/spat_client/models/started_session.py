from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.configuration_record import ConfigurationRecord
  from ..models.session_record import SessionRecord
  from ..models.task_item import TaskItem
  from ..models.task_record import TaskRecord





T = TypeVar("T", bound="StartedSession")



@_attrs_define
class StartedSession:
    """ A started crowd session: the token, the assigned configuration and what to place.

        Attributes:
            configuration (ConfigurationRecord): One world configuration: the thesis's JSON layout with ids.
            items (list[TaskItem]):
            session (SessionRecord):
            task (TaskRecord):
            token (str): Send as `Authorization: Bearer <token>` on this session's calls. Shown once.
     """

    configuration: ConfigurationRecord
    items: list[TaskItem]
    session: SessionRecord
    task: TaskRecord
    token: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.configuration_record import ConfigurationRecord # noqa: PLC0415
        from ..models.session_record import SessionRecord # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        from ..models.task_record import TaskRecord # noqa: PLC0415
        configuration = self.configuration.to_dict()

        items = []
        for items_item_data in self.items:
            items_item = items_item_data.to_dict()
            items.append(items_item)



        session = self.session.to_dict()

        task = self.task.to_dict()

        token = self.token


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "configuration": configuration,
            "items": items,
            "session": session,
            "task": task,
            "token": token,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.configuration_record import ConfigurationRecord # noqa: PLC0415
        from ..models.session_record import SessionRecord # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        from ..models.task_record import TaskRecord # noqa: PLC0415
        d = dict(src_dict)
        configuration = ConfigurationRecord.from_dict(d.pop("configuration"))




        items = []
        _items = d.pop("items")
        for items_item_data in (_items):
            items_item = TaskItem.from_dict(items_item_data)



            items.append(items_item)


        session = SessionRecord.from_dict(d.pop("session"))




        task = TaskRecord.from_dict(d.pop("task"))




        token = d.pop("token")

        started_session = cls(
            configuration=configuration,
            items=items,
            session=session,
            task=task,
            token=token,
        )


        started_session.additional_properties = d
        return started_session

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
