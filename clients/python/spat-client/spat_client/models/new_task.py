from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, BinaryIO, TextIO, TYPE_CHECKING, Generator

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

from ..types import UNSET, Unset
from typing import cast

if TYPE_CHECKING:
  from ..models.learn_params import LearnParams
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
            params (LearnParams | None | Unset):
            public (bool | Unset): Whether the task's template, plans and placement answers are readable without a
                token (default false: they need the admin or a token scoped to the task).
     """

    items: list[TaskItem]
    name: str
    world_id: int
    description: str | Unset = UNSET
    params: LearnParams | None | Unset = UNSET
    public: bool | Unset = UNSET





    def to_dict(self) -> dict[str, Any]:
        from ..models.learn_params import LearnParams # noqa: PLC0415
        from ..models.task_item import TaskItem # noqa: PLC0415
        items = []
        for items_item_data in self.items:
            items_item = items_item_data.to_dict()
            items.append(items_item)



        name = self.name

        world_id = self.world_id

        description = self.description

        params: dict[str, Any] | None | Unset
        if isinstance(self.params, Unset):
            params = UNSET
        elif isinstance(self.params, LearnParams):
            params = self.params.to_dict()
        else:
            params = self.params

        public = self.public


        field_dict: dict[str, Any] = {}

        field_dict.update({
            "items": items,
            "name": name,
            "world_id": world_id,
        })
        if description is not UNSET:
            field_dict["description"] = description
        if params is not UNSET:
            field_dict["params"] = params
        if public is not UNSET:
            field_dict["public"] = public

        return field_dict



    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.learn_params import LearnParams # noqa: PLC0415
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

        def _parse_params(data: object) -> LearnParams | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                params_type_0 = LearnParams.from_dict(data)



                return params_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(LearnParams | None | Unset, data)

        params = _parse_params(d.pop("params", UNSET))


        public = d.pop("public", UNSET)

        new_task = cls(
            items=items,
            name=name,
            world_id=world_id,
            description=description,
            params=params,
            public=public,
        )

        return new_task

