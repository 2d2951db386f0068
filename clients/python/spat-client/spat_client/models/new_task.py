from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.task_item import TaskItem





T = TypeVar("T", bound="NewTask")



@_attrs_define
class NewTask:
    """ 
        Attributes:
            items (list[TaskItem]): Items a demonstration places, with counts.
            name (str):
            world_id (int):
            description (str | Unset):
     """

    items: list[TaskItem]
    name: str
    world_id: int
    description: str | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.task_item import TaskItem # noqa: PLC0415
        items = []
        for items_item_data in self.items:
            items_item = items_item_data.to_dict()
            items.append(items_item)



        name = self.name

        world_id = self.world_id

        description = self.description


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "name": name,
            "world_id": world_id,
        })
        if description is not UNSET:
            field_dict["description"] = description

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.task_item import TaskItem # noqa: PLC0415
        d = dict(src_dict)
        items = []
        _items = d.pop("items")
        for items_item_data in (_items):
            items_item = TaskItem.from_dict(items_item_data)



            items.append(items_item)


        name = d.pop("name")

        world_id = d.pop("world_id")

        description = d.pop("description", UNSET)

        new_task = cls(
            items=items,
            name=name,
            world_id=world_id,
            description=description,
        )

        return new_task

