from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from typing import cast

if TYPE_CHECKING:
  from ..models.learn_params import LearnParams
  from ..models.task_item import TaskItem





T = TypeVar("T", bound="PagedTaskViewItemsItem")



@_attrs_define
class PagedTaskViewItemsItem:
    """ A task with its demonstration counts.

        Attributes:
            created_at (int): Epoch milliseconds (UTC).
            description (str):
            id (int):
            items (list[TaskItem]):
            name (str):
            world_id (int):
            completed_sessions (int):
            params (LearnParams): Parameters of dataset generation (Alg. 2), EM (§2.4), the choice of K (Alg. 1 or a
                noise-aware method), ranking (Eq. 5.2, 6.1) and validity (π ≤ δ). Every field has a
                default; JSON may give any subset.
            placements (int):
            public (bool): Whether the template, plans and placement answers are public.
            sessions (int):
     """

    created_at: int
    description: str
    id: int
    items: list[TaskItem]
    name: str
    world_id: int
    completed_sessions: int
    params: LearnParams
    placements: int
    public: bool
    sessions: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)





    def to_dict(self) -> dict[str, Any]:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        created_at = self.created_at

        description = self.description

        id = self.id

        items = []
        for items_item_data in self.items:
            items_item = items_item_data.to_dict()
            items.append(items_item)



        name = self.name

        world_id = self.world_id

        completed_sessions = self.completed_sessions

        params = self.params.to_dict()

        placements = self.placements

        public = self.public

        sessions = self.sessions


        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update({
            "created_at": created_at,
            "description": description,
            "id": id,
            "items": items,
            "name": name,
            "world_id": world_id,
            "completed_sessions": completed_sessions,
            "params": params,
            "placements": placements,
            "public": public,
            "sessions": sessions,
        })

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        d = dict(src_dict)
        created_at = d.pop("created_at")

        description = d.pop("description")

        id = d.pop("id")

        items = []
        _items = d.pop("items")
        for items_item_data in (_items):
            items_item = TaskItem.from_dict(items_item_data)



            items.append(items_item)


        name = d.pop("name")

        world_id = d.pop("world_id")

        completed_sessions = d.pop("completed_sessions")

        params = LearnParams.from_dict(d.pop("params"))




        placements = d.pop("placements")

        public = d.pop("public")

        sessions = d.pop("sessions")

        paged_task_view_items_item = cls(
            created_at=created_at,
            description=description,
            id=id,
            items=items,
            name=name,
            world_id=world_id,
            completed_sessions=completed_sessions,
            params=params,
            placements=placements,
            public=public,
            sessions=sessions,
        )


        paged_task_view_items_item.additional_properties = d
        return paged_task_view_items_item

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
