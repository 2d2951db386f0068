from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.configuration_record import ConfigurationRecord
  from ..models.placement_record import PlacementRecord
  from ..models.session_record import SessionRecord
  from ..models.task_item import TaskItem
  from ..models.task_record import TaskRecord





T = TypeVar("T", bound="SessionView")



@_attrs_define
class SessionView:
    """ A session's state, for resuming after a reload.

        Attributes:
            configuration (ConfigurationRecord): One world configuration: the thesis's JSON layout with ids.
            next_seq (int): The next free sequence number.
            placements (list[PlacementRecord]):
            remaining (list[TaskItem]): Items still to place, with counts.
            session (SessionRecord):
            task (TaskRecord):
     """

    configuration: ConfigurationRecord
    next_seq: int
    placements: list[PlacementRecord]
    remaining: list[TaskItem]
    session: SessionRecord
    task: TaskRecord
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.configuration_record import ConfigurationRecord # noqa: PLC0415
        from ..models.placement_record import PlacementRecord # noqa: PLC0415
        from ..models.session_record import SessionRecord # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        from ..models.task_record import TaskRecord # noqa: PLC0415
        configuration = self.configuration.to_dict()

        next_seq = self.next_seq

        placements = []
        for placements_item_data in self.placements:
            placements_item = placements_item_data.to_dict()
            placements.append(placements_item)



        remaining = []
        for remaining_item_data in self.remaining:
            remaining_item = remaining_item_data.to_dict()
            remaining.append(remaining_item)



        session = self.session.to_dict()

        task = self.task.to_dict()


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "configuration": configuration,
            "next_seq": next_seq,
            "placements": placements,
            "remaining": remaining,
            "session": session,
            "task": task,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.configuration_record import ConfigurationRecord # noqa: PLC0415
        from ..models.placement_record import PlacementRecord # noqa: PLC0415
        from ..models.session_record import SessionRecord # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        from ..models.task_record import TaskRecord # noqa: PLC0415
        d = dict(src_dict)
        configuration = ConfigurationRecord.from_dict(d.pop("configuration"))




        next_seq = d.pop("next_seq")

        placements = []
        _placements = d.pop("placements")
        for placements_item_data in (_placements):
            placements_item = PlacementRecord.from_dict(placements_item_data)



            placements.append(placements_item)


        remaining = []
        _remaining = d.pop("remaining")
        for remaining_item_data in (_remaining):
            remaining_item = TaskItem.from_dict(remaining_item_data)



            remaining.append(remaining_item)


        session = SessionRecord.from_dict(d.pop("session"))




        task = TaskRecord.from_dict(d.pop("task"))




        session_view = cls(
            configuration=configuration,
            next_seq=next_seq,
            placements=placements,
            remaining=remaining,
            session=session,
            task=task,
        )


        session_view.additional_properties = d
        return session_view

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
